// The preview's colours: adjacent clusters never share a colour, and stay clearly apart.
#include <catch2/catch.hpp>

#include "meshes.h"
#include "meshseq/output/palette.h"

using namespace meshseq;

TEST_CASE("Adjacent clusters get colours clearly apart", "[palette]") {
  // A strip of 12 bands of 2 columns, each band a cluster: every band touches the next.
  const TriangleMesh m = test::grid(23, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = 100 + static_cast<int>(m.V[v].x()) / 2;
  const auto colours = cluster_palette(Adjacency(m.V.size(), m.F), labels);
  REQUIRE(colours.size() == 12);
  for (int c = 100; c < 111; ++c) {
    CHECK(colours.at(c) != colours.at(c + 1));
    CHECK(colour_distance(colours.at(c), colours.at(c + 1)) >= kClearColours);
  }
  CHECK(colour_distance({0x87, 0x56, 0x92}, {0x60, 0x4E, 0x97}) < kClearColours);  // purple, violet
}
