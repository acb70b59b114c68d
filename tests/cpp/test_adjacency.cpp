// Adjacency of a mesh: neighbours from the triangles, and vertices at one position taken as one.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

#include "meshes.h"
#include "meshseq/segmentation/adjacency.h"

using namespace meshseq;

namespace {
std::set<int> neighbours(const Adjacency& adj, int v) {
  const auto r = adj.neighbours(v);
  return std::set<int>(r.begin(), r.end());
}
}  // namespace

TEST_CASE("Vertices at one position are one for the adjacency", "[adjacency]") {
  // Two triangles p0 p1 p2 and p1 p3 p2 saved unwelded: 0 p0, 1 p1, 2 p2, 3 p1, 4 p3, 5 p2.
  TriangleMesh m;
  m.V = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.F = {{0, 1, 2}, {3, 4, 5}};
  const Adjacency welded(m);
  CHECK(neighbours(welded, 0) == std::set<int>{1, 2, 3, 5});  // p1 and p2, both copies
  CHECK(neighbours(welded, 4) == std::set<int>{1, 2, 3, 5});
  CHECK(neighbours(welded, 1) == std::set<int>{0, 2, 4, 5});  // not its own copy 3
  CHECK(neighbours(welded, 3) == neighbours(welded, 1));
  const Adjacency plain(m.V.size(), m.F);  // the triangles alone: two separate pieces
  CHECK(neighbours(plain, 0) == std::set<int>{1, 2});
  CHECK(neighbours(plain, 4) == std::set<int>{3, 5});
}

TEST_CASE("A mesh without shared positions has the triangles' adjacency", "[adjacency]") {
  const TriangleMesh m = test::grid(4, 3);
  const Adjacency a(m), b(m.V.size(), m.F);
  REQUIRE(a.size() == b.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) CHECK(neighbours(a, static_cast<int>(v)) == neighbours(b, static_cast<int>(v)));
}
