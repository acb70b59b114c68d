// The mesh types of meshseq.
//
// TriangleMesh  V (#V by 3 vertex positions), F (#F by 3 zero-based vertex indices):
//               what the readers return and the bindings exchange as numpy arrays.
// Mesh          CGAL::Surface_mesh over double precision points: frame 0 of a sequence,
//               whose per-vertex data (tracked position, displacement, cluster) live in
//               property maps.
#pragma once
#include <array>
#include <vector>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <Eigen/Dense>

namespace meshseq {

using Kernel = CGAL::Simple_cartesian<double>;
using Point3 = Kernel::Point_3;
using Vector3 = Kernel::Vector_3;
using Mesh = CGAL::Surface_mesh<Point3>;
using VertexIndex = Mesh::Vertex_index;

struct TriangleMesh {
  std::vector<Eigen::Vector3d> V;
  std::vector<std::array<int, 3>> F;
};

// Surface_mesh of the triangle mesh; faces Surface_mesh cannot take (non-manifold)
// are counted in *refused and left out (the adjacency is built from F, so they still
// connect their vertices).
Mesh to_surface_mesh(const TriangleMesh& m, std::size_t* refused = nullptr);

// Length of the diagonal of the axis-aligned bounding box of V (0 for no vertex).
double bbox_diagonal(const std::vector<Eigen::Vector3d>& V);

}  // namespace meshseq
