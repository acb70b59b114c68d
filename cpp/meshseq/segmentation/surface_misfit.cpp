#include "meshseq/segmentation/surface_misfit.h"

#include <algorithm>
#include <stdexcept>

#include "meshseq/matching/projection.h"
#include "meshseq/parallel.h"
#include "meshseq/segmentation/surface_kinds.h"

namespace meshseq {

SurfaceMisfit::SurfaceMisfit(const std::vector<std::vector<int>>& labels,
                             const std::vector<std::map<int, ClusterKind>>& kinds,
                             const std::vector<Eigen::Vector3d>& X0, double t_transf, int frames)
    : vertices_(X0.size()), t_transf_(t_transf), frames_(SurfaceKinds::spread_frames(frames)) {
  if (labels.size() != kinds.size()) throw std::invalid_argument("SurfaceMisfit: one kind map per labelling");
  for (std::size_t j = 0; j < labels.size(); ++j) {
    if (labels[j].size() != X0.size()) throw std::invalid_argument("SurfaceMisfit: one label per frame-0 vertex");
    std::map<int, std::vector<int>> members;
    for (std::size_t v = 0; v < labels[j].size(); ++v) members[labels[j][v]].push_back(static_cast<int>(v));
    Tally t;
    t.floor = 0.0;
    for (const auto& [id, m] : members) {
      const auto k = kinds[j].find(id);
      Sample c{k == kinds[j].end() ? ClusterKind::rigid : k->second, ClusterSample(m, X0, kMaxPoints), 1.0};
      c.weight = static_cast<double>(m.size()) / static_cast<double>(c.points.members.size());
      t.floor = t.floor == 0.0 ? c.weight : std::min(t.floor, c.weight);
      t.clusters.push_back(std::move(c));
    }
    tally_.push_back(std::move(t));
  }
}

void SurfaceMisfit::add_frame(const std::vector<Eigen::Vector3d>& Xf, const TriangleMesh& mesh) {
  if (Xf.size() != vertices_) throw std::invalid_argument("SurfaceMisfit: one position per frame-0 vertex");
  const SurfaceQueries surface(mesh);
  // The sampled points of one cluster left further than t_transf.
  auto off_of = [&](const Sample& c) {
    std::vector<double> distances;
    if (c.kind == ClusterKind::static_) {
      distances = c.points.rest_distances(surface);
    } else {
      const auto fits = c.points.fit_onto(surface, Xf, c.kind == ClusterKind::stretched);
      distances = c.kind == ClusterKind::rigid ? fits.rigid.distances : fits.stretch.distances;
    }
    // A fit that blew up (no finite distance) leaves every point off.
    if (distances.empty()) return static_cast<double>(c.points.at_rest.size());
    return static_cast<double>(std::count_if(distances.begin(), distances.end(), [&](double d) { return d > t_transf_; }));
  };
  // Every cluster of every segmentation is fitted on its own: spread over the cores (the tree's
  // queries are read-only), summed in order after.
  std::vector<std::pair<Tally*, const Sample*>> work;
  for (Tally& t : tally_)
    for (const Sample& c : t.clusters) work.emplace_back(&t, &c);
  std::vector<double> off(work.size(), 0.0);
  parallel_for(work.size(), [&](std::size_t i) { off[i] = off_of(*work[i].second); });
  for (std::size_t i = 0; i < work.size(); ++i) {
    Tally& t = *work[i].first;
    const Sample& c = *work[i].second;
    t.over += c.weight * off[i];
    t.total += c.weight * static_cast<double>(c.points.at_rest.size());
  }
}

std::vector<double> SurfaceMisfit::errors() const {
  std::vector<double> out;
  for (const Tally& t : tally_) out.push_back(t.total > 0.0 ? std::max(t.over, t.floor) / t.total : 0.0);
  return out;
}

}  // namespace meshseq
