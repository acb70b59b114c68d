// Projection, nearest vertices, remapping, .npy and decimation on hand-checkable inputs.
#include <catch2/catch.hpp>

#include <filesystem>
#include <set>

#include "meshes.h"
#include "meshseq/io/mesh_io.h"
#include "meshseq/io/npy.h"
#include "meshseq/matching/decimate.h"
#include "meshseq/matching/projection.h"
#include "meshseq/matching/surface_patches.h"
#include "meshseq/remapping/remap.h"

using namespace meshseq;

namespace {
// The unit square in z = 0 as two triangles.
TriangleMesh square() {
  TriangleMesh m;
  m.V = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.F = {{0, 1, 2}, {0, 2, 3}};
  return m;
}
TriangleMesh grid(int n) { return test::grid(n, n); }
}  // namespace

TEST_CASE("Closest points on a square", "[projection]") {
  const auto P = project_closest(square(), {{0.25, 0.5, 2.0}, {2.0, 0.5, -1.0}, {-1, -1, 0}});
  CHECK((P[0] - Eigen::Vector3d(0.25, 0.5, 0)).norm() < 1e-12);
  CHECK((P[1] - Eigen::Vector3d(1.0, 0.5, 0)).norm() < 1e-12);
  CHECK((P[2] - Eigen::Vector3d(0, 0, 0)).norm() < 1e-12);
}

TEST_CASE("Surface queries: the closest point, its triangle's normal, the same from a hint", "[projection]") {
  const SurfaceQueries s(square());
  const std::vector<Eigen::Vector3d> Q{{0.25, 0.5, 2.0}, {2.0, 0.5, -1.0}, {0.9, 0.2, -0.5}};
  const ClosestPoints c = s.closest(Q, {}, 2);
  CHECK((c.points[0] - Eigen::Vector3d(0.25, 0.5, 0)).norm() < 1e-12);
  CHECK((c.points[1] - Eigen::Vector3d(1.0, 0.5, 0)).norm() < 1e-12);
  CHECK(c.faces[2] == 0);  // (0.9, 0.2) lies in triangle {0, 1, 2}
  for (const auto& n : c.normals) CHECK((n - Eigen::Vector3d(0, 0, 1)).norm() < 1e-12);
  // A hint on the wrong triangle (the other one, whose plane holds the answer too) still
  // gives the exact closest point.
  const ClosestPoints h = s.closest(Q, {1, 0, 1}, 1);
  for (std::size_t k = 0; k < Q.size(); ++k) CHECK((h.points[k] - c.points[k]).norm() < 1e-12);
}

TEST_CASE("Phong tessellation: planes and vertices stay, chords of a sphere move out", "[projection]") {
  const SurfaceQueries flat(square());
  const auto P = flat.phong({{0.25, 0.5, 0.0}, {0.9, 0.2, 0.0}}, {1, 0});
  CHECK((P[0] - Eigen::Vector3d(0.25, 0.5, 0)).norm() < 1e-12);
  CHECK((P[1] - Eigen::Vector3d(0.9, 0.2, 0)).norm() < 1e-12);
  // The octahedron on the unit sphere: every vertex normal is the vertex's direction, so the
  // centre (1, 1, 1) / 3 of face (x, y, z) lifts by sum_i 1/3 x 2/3 e_i to (5, 5, 5) / 9, at
  // 0.962 from the centre instead of the flat 0.577; a vertex stays where it is.
  TriangleMesh oct;
  oct.V = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  oct.F = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  const SurfaceQueries s(oct);
  const auto L = s.phong({Eigen::Vector3d(1, 1, 1) / 3.0, {1, 0, 0}}, {0, 0});
  CHECK((L[0] - Eigen::Vector3d(5, 5, 5) / 9.0).norm() < 1e-12);
  CHECK((L[1] - Eigen::Vector3d(1, 0, 0)).norm() < 1e-12);
  CHECK_THROWS(s.phong({{0, 0, 0}}, {8}));
  // A mesh without triangles: every query answers itself, face -1, and stays there.
  TriangleMesh none;
  none.V = {{0, 0, 0}};
  const SurfaceQueries empty(none);
  const ClosestPoints c = empty.closest({{0.1, 0.2, 0.3}});
  CHECK(c.faces[0] == -1);
  CHECK(c.points[0] == Eigen::Vector3d(0.1, 0.2, 0.3));
  CHECK(empty.phong(c.points, c.faces)[0] == Eigen::Vector3d(0.1, 0.2, 0.3));
}

TEST_CASE("Surface patches follow the mesh, not the space around it", "[patches]") {
  // Two unit grids 0.1 apart in z: near in space, apart along the surface.
  TriangleMesh two = grid(4);
  const std::size_t n = two.V.size();
  for (std::size_t v = 0; v < n; ++v) two.V.push_back(two.V[v] + Eigen::Vector3d(0, 0, 0.1));
  const std::size_t f = two.F.size();
  for (std::size_t k = 0; k < f; ++k)
    two.F.push_back({two.F[k][0] + static_cast<int>(n), two.F[k][1] + static_cast<int>(n), two.F[k][2] + static_cast<int>(n)});
  const auto rows = surface_patches(two, {0, 12}, 9);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0][0] == 0);
  for (int v : rows[0]) CHECK((v >= 0 && v < static_cast<int>(n)));  // never the other sheet
  for (int v : rows[1]) CHECK((v >= 0 && v < static_cast<int>(n)));
  // Nearest first: the corner's own edge neighbours come before the diagonal one.
  CHECK(std::set<int>(rows[0].begin() + 1, rows[0].begin() + 3) == std::set<int>{1, 5});
  // A component smaller than the patch: padded with -1.
  const auto small = surface_patches(square(), {0}, 6);
  CHECK(small[0][3] >= 0);
  CHECK(small[0][4] == -1);
  CHECK(small[0][5] == -1);
}

TEST_CASE("Tangent-plane projection drops the normal component", "[projection]") {
  const auto P = project_tangent(square(), {{0.9, 0.8, 0.3}});
  CHECK(std::abs(P[0].z()) < 1e-12);
  CHECK((P[0].head<2>() - Eigen::Vector2d(0.9, 0.8)).norm() < 1e-12);
}

TEST_CASE("Nearest vertices", "[projection]") {
  const auto n = nearest_vertices(square().V, {{0.9, 0.1, 0}, {0.1, 0.8, 3}, {0.6, 0.6, 0}});
  CHECK(n == std::vector<int>{1, 3, 2});
}

TEST_CASE("Remapping: majority, voting, and a component nothing reached", "[remap]") {
  TriangleMesh m = grid(4);  // 25 vertices
  const std::size_t first = m.V.size();
  for (const auto& v : grid(1).V) m.V.push_back(v + Eigen::Vector3d(10, 0, 0));  // a separate square
  for (const auto& f : grid(1).F) m.F.push_back({f[0] + int(first), f[1] + int(first), f[2] + int(first)});
  // Three frame-0 vertices reach vertex 0 (two with label 7, one with 3); one reaches vertex 24.
  const std::vector<int> tracked = {0, 0, 0, 24};
  const std::vector<int> labels0 = {7, 7, 3, 5};
  RemapStats st;
  const auto l = remap_labels(m, tracked, labels0, &st);
  CHECK(l[0] == 7);
  CHECK(l[24] == 5);
  CHECK(st.matched == 2);
  CHECK(st.voted == 23);
  CHECK(st.nearest == 4);
  for (int v : l) CHECK((v == 7 || v == 5));
  // The separate square is nearest to vertex 24's corner (x = 4): label 5.
  for (std::size_t v = first; v < m.V.size(); ++v) CHECK(l[v] == 5);
}

TEST_CASE("Remapping: a speck of a label cut off from its largest piece rejoins its neighbours", "[remap]") {
  const TriangleMesh m = grid(8);  // 81 vertices; vertex (i, j) is 9 i + j
  // Every vertex reached by itself: label 0 for i < 4, label 1 for i >= 4, except a speck of
  // label 1 at (1, 4) inside label 0, and a lone vertex of label 2 at (7, 7) inside label 1.
  std::vector<int> tracked, labels0;
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; j <= 8; ++j) {
      tracked.push_back(9 * i + j);
      labels0.push_back(i < 4 ? 0 : 1);
    }
  labels0[9 * 1 + 4] = 1;
  labels0[9 * 7 + 7] = 2;
  RemapStats st;
  const auto kept = remap_labels(m, tracked, labels0, &st);
  CHECK(kept == labels0);  // min_piece 0: as carried
  CHECK(st.rejoined == 0);
  const auto l = remap_labels(m, tracked, labels0, &st, 5);
  CHECK(l[9 * 1 + 4] == 0);  // the speck: cut off from label 1's largest piece, under 5
  CHECK(st.rejoined == 1);
  CHECK(l[9 * 7 + 7] == 2);  // a label's largest piece stays, however small
  for (std::size_t v = 0; v < l.size(); ++v)
    if (v != 9 * 1 + 4) CHECK(l[v] == labels0[v]);
  // A piece at least min_piece stays: the speck at min_piece 1 is not under it.
  CHECK(remap_labels(m, tracked, labels0, &st, 1) == labels0);
}

TEST_CASE(".npy round trip, and refusal of another dtype", "[npy]") {
  const auto dir = std::filesystem::temp_directory_path() / ("meshseq_npy_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<int> ints = {3, -1, 7, 42};
  const std::vector<Eigen::Vector3d> pts = {{1, 2, 3}, {-4.5, 0, 1e-9}};
  write_npy_int((dir / "i.npy").string(), ints);
  write_npy_points((dir / "p.npy").string(), pts);
  CHECK(read_npy_int((dir / "i.npy").string()) == ints);
  const auto back = read_npy_points((dir / "p.npy").string());
  REQUIRE(back.size() == 2);
  CHECK((back[1] - pts[1]).norm() == 0.0);
  CHECK_THROWS_AS(read_npy_int((dir / "p.npy").string()), MeshError);
  CHECK_THROWS_AS(read_npy_points((dir / "missing.npy").string()), MeshError);
}

TEST_CASE("Decimation keeps original vertices and reaches the target", "[decimate]") {
  const TriangleMesh m = grid(20);  // 441 vertices, an open sheet
  const Decimated d = decimate(m, 200, 1);
  CHECK(d.mesh.V.size() <= 210);
  CHECK(d.mesh.V.size() >= 190);
  REQUIRE(d.original.size() == d.mesh.V.size());
  std::set<int> seen;
  for (std::size_t k = 0; k < d.original.size(); ++k) {
    CHECK((d.mesh.V[k] - m.V[d.original[k]]).norm() == 0.0);
    seen.insert(d.original[k]);
  }
  CHECK(seen.size() == d.original.size());
  for (const auto& f : d.mesh.F)
    for (int i : f) CHECK((i >= 0 && i < static_cast<int>(d.mesh.V.size())));
}
