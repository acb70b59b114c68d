// SequenceStatic on a 12 x 2 strip labelled one static cluster: its far end (x > 8, 24 vertices)
// drifts along y by a tenth of t_static a frame, less than any step's static test sees; from
// frame 0 it reaches t_static at frame 10. The piece is found with exactly those vertices,
// dated from the step that made frame 10; a drift that never adds up to t_static, or a region
// under min_size, gives none.
#include <catch2/catch.hpp>

#include "meshes.h"
#include "meshseq/segmentation/sequence_static.h"

using namespace meshseq;

namespace {
constexpr double kStatic = 0.01;

std::vector<MovingPiece> pieces_of_drift(double per_frame, int frames, std::size_t min_size, double from_x = 8.0) {
  const TriangleMesh m = test::grid(12, 2);
  const std::vector<int> labels(m.V.size(), 0);
  SequenceStatic s(Adjacency(m.V.size(), m.F), labels, {{0, ClusterKind::static_}}, m.V, kStatic, min_size);
  for (int f = 1; f <= frames; ++f) {
    std::vector<Eigen::Vector3d> X = m.V;
    for (auto& x : X)
      if (x.x() > from_x) x.y() += per_frame * f;
    s.add_frame(X);
  }
  return s.pieces();
}
}  // namespace

TEST_CASE("A slow drift inside a static cluster is a moving piece once it adds up to t_static", "[static]") {
  const auto p = pieces_of_drift(0.1 * kStatic, 14, 10);
  REQUIRE(p.size() == 1);
  CHECK(p[0].parent == 0);
  CHECK(p[0].members.size() == 12);  // x = 9 .. 12, three vertices each
  CHECK(p[0].first_frame == 9);      // frame 10 is the first at 1.0 x t_static: the step 9 made it
}

TEST_CASE("A drift that stays under t_static, or a region under min_size, is no piece", "[static]") {
  CHECK(pieces_of_drift(0.1 * kStatic, 9, 10).empty());        // 0.9 t_static at most
  CHECK(pieces_of_drift(0.1 * kStatic, 14, 13).empty());       // 12 vertices, min_size 13
  CHECK(pieces_of_drift(0.1 * kStatic, 14, 10, 11.0).empty());  // x = 12 only: 3 vertices
}
