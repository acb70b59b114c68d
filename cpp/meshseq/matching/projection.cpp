#include "meshseq/matching/projection.h"

#include "meshseq/parallel.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Kd_tree.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/property_map.h>

#include <boost/iterator/counting_iterator.hpp>

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace meshseq {

namespace {
using Triangle = Kernel::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point3 pt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d eig(const Point3& p) { return {p.x(), p.y(), p.z()}; }

// k-d tree over vertex indices, positions looked up in a vector.
struct PointOf {
  using key_type = std::size_t;
  using value_type = Point3;
  using reference = const Point3&;
  using category = boost::readable_property_map_tag;
  const std::vector<Point3>* pts;
  friend reference get(const PointOf& m, key_type k) { return (*m.pts)[k]; }
};
using Traits = CGAL::Search_traits_adapter<std::size_t, PointOf, CGAL::Search_traits_3<Kernel>>;
using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
using KdTree = Search::Tree;
}  // namespace

std::vector<int> nearest_vertices(const std::vector<Eigen::Vector3d>& V, const std::vector<Eigen::Vector3d>& Q) {
  std::vector<Point3> pts;
  pts.reserve(V.size());
  for (const auto& v : V) pts.push_back(pt(v));
  PointOf pmap{&pts};
  KdTree tree(boost::counting_iterator<std::size_t>(0), boost::counting_iterator<std::size_t>(pts.size()),
              KdTree::Splitter(), Traits(pmap));
  std::vector<int> out(Q.size(), -1);
  for (std::size_t k = 0; k < Q.size(); ++k) {
    Search s(tree, pt(Q[k]), 1, 0, true, Search::Distance(pmap));
    if (s.begin() != s.end()) out[k] = static_cast<int>(s.begin()->first);
  }
  return out;
}

std::vector<Eigen::Vector3d> vertex_normals(const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3d> normal(mesh.V.size(), Eigen::Vector3d::Zero());
  for (const auto& f : mesh.F) {
    const Eigen::Vector3d n = (mesh.V[f[1]] - mesh.V[f[0]]).cross(mesh.V[f[2]] - mesh.V[f[0]]);  // 2 x area
    for (int i : f) normal[i] += n;
  }
  for (auto& n : normal) {
    const double len = n.norm();
    n = len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
  }
  return normal;
}

struct SurfaceQueries::Impl {
  std::vector<Triangle> tris;
  std::vector<Eigen::Vector3d> normals;
  TriangleMesh mesh;
  std::vector<Eigen::Vector3d> vertex_normals;
  Tree tree;
};

SurfaceQueries::SurfaceQueries(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->mesh = mesh;
  impl_->vertex_normals = vertex_normals(mesh);
  impl_->tris.reserve(mesh.F.size());
  for (const auto& f : mesh.F) {
    impl_->tris.emplace_back(pt(mesh.V[f[0]]), pt(mesh.V[f[1]]), pt(mesh.V[f[2]]));
    const Eigen::Vector3d n = (mesh.V[f[1]] - mesh.V[f[0]]).cross(mesh.V[f[2]] - mesh.V[f[0]]);
    const double len = n.norm();
    impl_->normals.push_back(len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero());
  }
  if (impl_->tris.empty()) return;
  impl_->tree.insert(impl_->tris.begin(), impl_->tris.end());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
  impl_->tree.closest_point(pt(mesh.V[mesh.F[0][0]]));  // builds the search structure before it is shared
}

SurfaceQueries::~SurfaceQueries() = default;

ClosestPoints SurfaceQueries::closest(const std::vector<Eigen::Vector3d>& Q, const std::vector<int>& hints,
                                      unsigned threads) const {
  // Without triangles every query answers itself, with a zero normal and face -1.
  ClosestPoints out{Q, std::vector<Eigen::Vector3d>(Q.size(), Eigen::Vector3d::Zero()),
                    std::vector<int>(Q.size(), -1)};
  if (impl_->tris.empty() || Q.empty()) return out;
  if (!hints.empty() && hints.size() != Q.size()) throw std::invalid_argument("closest: one hint per point");
  const auto first = impl_->tris.cbegin();
  const auto query = [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to; ++k) {
      const Point3 q = pt(Q[k]);
      Tree::Point_and_primitive_id hit;
      const int h = hints.empty() ? -1 : hints[k];
      if (h >= 0 && static_cast<std::size_t>(h) < impl_->tris.size()) {
        const auto it = first + h;
        // The hint must lie on its triangle: the closest point of the triangle itself.
        const Point3 on = Kernel().construct_projected_point_3_object()(*it, q);
        hit = impl_->tree.closest_point_and_primitive(q, Tree::Point_and_primitive_id(on, it));
      } else {
        hit = impl_->tree.closest_point_and_primitive(q);
      }
      out.points[k] = eig(hit.first);
      out.faces[k] = static_cast<int>(hit.second - first);
      out.normals[k] = impl_->normals[static_cast<std::size_t>(out.faces[k])];
    }
  };
  if (threads == 0) threads = usable_cores();
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, Q.size() / 1024 + 1));
  std::vector<std::thread> pool;
  const std::size_t chunk = (Q.size() + threads - 1) / threads;
  for (unsigned i = 0; i < threads; ++i) {
    const std::size_t from = i * chunk, to = std::min(Q.size(), from + chunk);
    if (from < to) pool.emplace_back(query, from, to);
  }
  for (auto& th : pool) th.join();
  return out;
}

std::vector<Eigen::Vector3d> SurfaceQueries::phong(const std::vector<Eigen::Vector3d>& P,
                                                   const std::vector<int>& faces) const {
  if (faces.size() != P.size()) throw std::invalid_argument("phong: one triangle per point");
  const auto& V = impl_->mesh.V;
  const auto& N = impl_->vertex_normals;
  std::vector<Eigen::Vector3d> out(P.size());
  for (std::size_t k = 0; k < P.size(); ++k) {
    const int f = faces[k];
    if (f < 0) {  // no triangle (closest() on a mesh without any): the point stays
      out[k] = P[k];
      continue;
    }
    if (static_cast<std::size_t>(f) >= impl_->mesh.F.size())
      throw std::invalid_argument("phong: a triangle index out of range");
    const auto& t = impl_->mesh.F[static_cast<std::size_t>(f)];
    const Eigen::Vector3d e0 = V[t[1]] - V[t[0]], e1 = V[t[2]] - V[t[0]], w = P[k] - V[t[0]];
    const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1);
    const double den = d00 * d11 - d01 * d01;
    if (!(den > 0.0)) {  // a degenerate triangle: no plane to lift from
      out[k] = P[k];
      continue;
    }
    const double b1 = (d11 * w.dot(e0) - d01 * w.dot(e1)) / den, b2 = (d00 * w.dot(e1) - d01 * w.dot(e0)) / den;
    const double b[3] = {1.0 - b1 - b2, b1, b2};
    Eigen::Vector3d lifted = P[k];
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d& n = N[t[i]];
      lifted -= b[i] * n.dot(P[k] - V[t[i]]) * n;  // b_i (pi_i(p) - p)
    }
    out[k] = lifted;
  }
  return out;
}

std::vector<Eigen::Vector3d> project_closest(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& Q) {
  return SurfaceQueries(mesh).closest(Q, {}, 1).points;
}

std::vector<Eigen::Vector3d> project_tangent(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& Q) {
  const std::vector<Eigen::Vector3d> normal = vertex_normals(mesh);
  const std::vector<int> near = nearest_vertices(mesh.V, Q);
  std::vector<Eigen::Vector3d> out(Q.size());
  for (std::size_t k = 0; k < Q.size(); ++k) {
    const Eigen::Vector3d& b = mesh.V[near[k]];
    const Eigen::Vector3d& n = normal[near[k]];
    out[k] = n.isZero() ? b : Eigen::Vector3d(Q[k] - n * n.dot(Q[k] - b));
  }
  return out;
}

}  // namespace meshseq
