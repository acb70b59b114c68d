#include "meshseq/matching/decimate.h"

#include <CGAL/Surface_mesh_simplification/Edge_collapse_visitor_base.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <boost/optional.hpp>
#include <random>
#include <stdexcept>

namespace meshseq {

namespace SMS = CGAL::Surface_mesh_simplification;

namespace {

// Cost: squared edge length, times a small random factor so that ties break at random.
struct JitteredLength {
  const std::vector<double>* jitter;
  template <typename Profile>
  boost::optional<typename Profile::FT> operator()(const Profile& profile,
                                                 const boost::optional<typename Profile::Point>&) const {
    const double l = CGAL::squared_distance(profile.p0(), profile.p1());
    return l * (*jitter)[static_cast<std::size_t>(profile.v0_v1()) / 2 % jitter->size()];
  }
};

// Placement: the collapsed edge becomes its source or target vertex (half-edge collapse).
struct KeepEndpoint {
  template <typename Profile>
  boost::optional<typename Profile::Point> operator()(const Profile& profile) const {
    return profile.p1();
  }
};

}  // namespace

Decimated decimate(const TriangleMesh& input, std::size_t target, std::uint64_t seed) {
  std::size_t refused = 0;
  Mesh mesh = to_surface_mesh(input, &refused);
  if (refused) throw std::invalid_argument("decimate: the mesh is not manifold");
  auto orig = mesh.add_property_map<VertexIndex, int>("v:original", -1).first;
  for (auto v : mesh.vertices()) orig[v] = static_cast<int>(v.idx());
  std::vector<double> jitter(4096);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(1.0, 1.5);
  for (auto& j : jitter) j = u(rng);
  const std::size_t edges_target =
      static_cast<std::size_t>(static_cast<double>(mesh.number_of_edges()) * target / std::max<std::size_t>(1, mesh.number_of_vertices()));
  SMS::Count_stop_predicate<Mesh> stop(edges_target);
  SMS::edge_collapse(mesh, stop, CGAL::parameters::get_cost(JitteredLength{&jitter}).get_placement(KeepEndpoint{}));
  mesh.collect_garbage();
  Decimated out;
  std::vector<int> index(mesh.number_of_vertices() + mesh.number_of_removed_vertices() + 1, -1);
  for (auto v : mesh.vertices()) {
    index[v.idx()] = static_cast<int>(out.mesh.V.size());
    const auto& p = mesh.point(v);
    out.mesh.V.emplace_back(p.x(), p.y(), p.z());
    out.original.push_back(orig[v]);
  }
  for (auto f : mesh.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (k < 3) t[k] = index[v.idx()];
      ++k;
    }
    if (k == 3) out.mesh.F.push_back(t);
  }
  return out;
}

}  // namespace meshseq
