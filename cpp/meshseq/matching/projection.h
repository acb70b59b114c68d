// Projection of registered points onto the next frame's surface (paper 3.2).
//
// project_closest(mesh, Q) -> P
//   P[k]: the exact closest point of Q[k] on the triangles of mesh (CGAL AABB tree).
// project_tangent(mesh, Q) -> P
//   the paper's projection: Q[k] onto the tangent plane of its nearest vertex of mesh,
//   along that vertex's normal (area-weighted face normals); where the vertex has no
//   normal (isolated), the vertex itself.
// nearest_vertices(V, Q) -> index of the vertex of V nearest to each Q[k] (k-d tree).
// Inputs are #Q by 3 points; mesh a TriangleMesh (V, F). Thread-safe, no global state.
#pragma once
#include <vector>

#include "meshseq/mesh.h"

namespace meshseq {

std::vector<Eigen::Vector3d> project_closest(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& Q);
std::vector<Eigen::Vector3d> project_tangent(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& Q);
std::vector<int> nearest_vertices(const std::vector<Eigen::Vector3d>& V, const std::vector<Eigen::Vector3d>& Q);

}  // namespace meshseq
