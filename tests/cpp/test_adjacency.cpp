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

TEST_CASE("clusters_within lists the labels within so many edges, by hand and by distance", "[adjacency]") {
  // A 6 x 1 strip of squares: columns i = 0 .. 6 of two vertices (i, 0), (i, 1), ids 2i, 2i + 1.
  // Labels by column: 0 0 | 1 1 1 | 2 2; one edge joins columns i and i + 1.
  const TriangleMesh m = test::grid(6, 1);
  const Adjacency adj(m);
  std::vector<int> labels(m.V.size());
  for (int i = 0; i <= 6; ++i) labels[2 * i] = labels[2 * i + 1] = i < 2 ? 0 : i < 5 ? 1 : 2;
  const auto one = clusters_within(adj, labels, 1);
  CHECK(one[0] == std::vector<int>{0});        // column 0
  CHECK(one[2] == std::vector<int>{0, 1});     // column 1, next to column 2
  CHECK(one[6] == std::vector<int>{1});        // column 3: 1 and 4 are two columns off
  CHECK(one[9] == std::vector<int>{1, 2});     // column 4
  const auto two = clusters_within(adj, labels, 2);
  CHECK(two[0] == std::vector<int>{0, 1});
  CHECK(two[6] == std::vector<int>{0, 1, 2});
  CHECK(clusters_within(adj, labels, 0)[6] == std::vector<int>{1});

  // On a grid with scattered labels, against the definition: every label at graph distance
  // <= rings (breadth first from each vertex).
  const TriangleMesh g = test::grid(9, 7);
  const Adjacency ga(g);
  std::vector<int> gl(g.V.size());
  for (std::size_t v = 0; v < gl.size(); ++v) gl[v] = static_cast<int>((v * 7919) % 13 < 9 ? v / 17 : 40 + v % 3);
  for (int rings : {1, 2, 3}) {
    const auto near = clusters_within(ga, gl, rings);
    for (std::size_t s = 0; s < gl.size(); ++s) {
      std::vector<int> dist(gl.size(), -1);
      std::vector<int> q{static_cast<int>(s)};
      dist[s] = 0;
      std::set<int> want;
      for (std::size_t k = 0; k < q.size(); ++k) {
        want.insert(gl[q[k]]);
        if (dist[q[k]] == rings) continue;
        for (int u : ga.neighbours(q[k]))
          if (dist[u] < 0) {
            dist[u] = dist[q[k]] + 1;
            q.push_back(u);
          }
      }
      CHECK(near[s] == std::vector<int>(want.begin(), want.end()));
    }
  }
}
