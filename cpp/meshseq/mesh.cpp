#include "meshseq/mesh.h"

namespace meshseq {

Mesh to_surface_mesh(const TriangleMesh& m, std::size_t* refused) {
  Mesh mesh;
  mesh.reserve(static_cast<Mesh::size_type>(m.V.size()), static_cast<Mesh::size_type>(3 * m.F.size()),
               static_cast<Mesh::size_type>(m.F.size()));
  for (const auto& v : m.V) mesh.add_vertex(Point3(v.x(), v.y(), v.z()));
  std::size_t bad = 0;
  for (const auto& f : m.F) {
    const auto face = mesh.add_face(VertexIndex(f[0]), VertexIndex(f[1]), VertexIndex(f[2]));
    if (face == Mesh::null_face()) ++bad;
  }
  if (refused) *refused = bad;
  return mesh;
}

double bbox_diagonal(const std::vector<Eigen::Vector3d>& V) {
  if (V.empty()) return 0.0;
  Eigen::Vector3d lo = V[0], hi = V[0];
  for (const auto& v : V) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return (hi - lo).norm();
}

}  // namespace meshseq
