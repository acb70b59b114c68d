// Projection of registered points onto the next frame's surface (paper 3.2).
//
// project_closest(mesh, Q) -> P
//   P[k]: the exact closest point of Q[k] on the triangles of mesh (CGAL AABB tree).
// project_tangent(mesh, Q) -> P
//   the paper's projection: Q[k] onto the tangent plane of its nearest vertex of mesh,
//   along that vertex's normal (area-weighted face normals); where the vertex has no
//   normal (isolated), the vertex itself.
// SurfaceQueries(mesh): one AABB tree over the triangles of mesh, for repeated queries.
//   closest(Q, hints, threads) -> (P, N, face): P as project_closest, N[k] the unit normal
//   of the triangle face[k] that P[k] lies on (zero for a degenerate triangle). hints, when
//   not empty, gives for every query a triangle near its answer (the answer of a previous,
//   nearby query), which the search starts from. The queries are shared among `threads`
//   threads (0: one a core it may run on, usable_cores()). For ICP, which needs the point
//   and the plane it lies in and asks again from nearby points at every iteration. On a mesh
//   without triangles every query answers itself, with a zero normal and face -1.
//   phong(P, faces) -> points: P[k], a point on triangle faces[k] (a closest() answer), moved
//   onto the Phong tessellation of the mesh (Boubekeur & Alexa, SIGGRAPH Asia 2008):
//   sum_i b_i pi_i(P[k]), b the barycentric coordinates of P[k] in its triangle and pi_i the
//   projection onto the tangent plane of the triangle's vertex i (its normal as
//   project_tangent's). A curved surface through the vertices: on a smooth surface the flat
//   triangles are chords, inside it on a convex part, and ICP against them draws a patch
//   whose points lie on the true surface towards the chords. Vertices and planar regions stay
//   where they are. A vertex with no normal (isolated, degenerate) projects nowhere (pi_i = id);
//   a point with face -1 (closest() on a mesh with no triangle) stays; a face index past the
//   last triangle throws std::invalid_argument.
// vertex_normals(mesh) -> unit normal of every vertex: the sum of its triangles' normals
//   weighted by their areas, normalised (zero for a vertex on no triangle of non-zero area).
// nearest_vertices(V, Q) -> index of the vertex of V nearest to each Q[k] (k-d tree).
// Inputs are #Q by 3 points; mesh a TriangleMesh (V, F). Thread-safe, no global state.
#pragma once
#include <memory>
#include <vector>

#include "meshseq/mesh.h"

namespace meshseq {

std::vector<Eigen::Vector3d> project_closest(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& Q);
std::vector<Eigen::Vector3d> project_tangent(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& Q);
struct ClosestPoints {
  std::vector<Eigen::Vector3d> points, normals;
  std::vector<int> faces;
};
class SurfaceQueries {
 public:
  explicit SurfaceQueries(const TriangleMesh& mesh);
  ~SurfaceQueries();
  SurfaceQueries(const SurfaceQueries&) = delete;
  SurfaceQueries& operator=(const SurfaceQueries&) = delete;
  ClosestPoints closest(const std::vector<Eigen::Vector3d>& Q, const std::vector<int>& hints = {},
                        unsigned threads = 0) const;
  std::vector<Eigen::Vector3d> phong(const std::vector<Eigen::Vector3d>& P, const std::vector<int>& faces) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
std::vector<int> nearest_vertices(const std::vector<Eigen::Vector3d>& V, const std::vector<Eigen::Vector3d>& Q);
std::vector<Eigen::Vector3d> vertex_normals(const TriangleMesh& mesh);

}  // namespace meshseq
