#include "meshseq/segmentation/surface_misfit.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <stdexcept>

#include "meshseq/fit/centred_points.h"
#include "meshseq/fit/fit_sums.h"
#include "meshseq/fit/horn.h"
#include "meshseq/fit/stretch_fit.h"
#include "meshseq/fit/surface_fit.h"
#include "meshseq/matching/projection.h"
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
      Sample c;
      const auto k = kinds[j].find(id);
      c.kind = k == kinds[j].end() ? ClusterKind::rigid : k->second;
      c.members = SurfaceKinds::sample_of(m, kMaxPoints);
      for (int v : c.members) c.at_rest.push_back(X0[v]);
      c.centre = centroid(c.at_rest);
      c.weight = static_cast<double>(m.size()) / static_cast<double>(c.members.size());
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
    const std::vector<Eigen::Vector3d>& X = c.at_rest;
    std::vector<double> distances;
    if (c.kind == ClusterKind::static_) {
      const ClosestPoints near = surface.closest(X, {}, 1);
      for (std::size_t k = 0; k < X.size(); ++k) distances.push_back((X[k] - near.points[k]).norm());
    } else {
      FitSums S;  // frame 0 -> the tracked positions, about the sample's centroid
      for (std::size_t k = 0; k < X.size(); ++k) S.add(X[k] - c.centre, Xf[c.members[k]] - c.centre);
      const SurfaceFit rigid = fit_onto_surface(X, fit_rigid(S).uncentred(c.centre), surface, MotionKind::rigid);
      distances = c.kind == ClusterKind::rigid
                      ? rigid.distances
                      : fit_stretch_onto_surface(X, fit_stretch(S).uncentred(c.centre), rigid.motion, surface).distances;
    }
    // A fit that blew up (no finite distance) leaves every point off.
    if (distances.empty()) return static_cast<double>(X.size());
    return static_cast<double>(std::count_if(distances.begin(), distances.end(), [&](double d) { return d > t_transf_; }));
  };
  // Every cluster of every segmentation is fitted on its own: spread over the cores (the tree's
  // queries are read-only), summed in order after.
  std::vector<std::pair<Tally*, const Sample*>> work;
  for (Tally& t : tally_)
    for (const Sample& c : t.clusters) work.emplace_back(&t, &c);
  std::vector<double> off(work.size(), 0.0);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < work.size(); i = next++) off[i] = off_of(*work[i].second);
  };
  const unsigned threads = std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()), work.size());
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  for (std::size_t i = 0; i < work.size(); ++i) {
    Tally& t = *work[i].first;
    const Sample& c = *work[i].second;
    t.over += c.weight * off[i];
    t.total += c.weight * static_cast<double>(c.at_rest.size());
  }
}

std::vector<double> SurfaceMisfit::errors() const {
  std::vector<double> out;
  for (const Tally& t : tally_) out.push_back(t.total > 0.0 ? std::max(t.over, t.floor) / t.total : 0.0);
  return out;
}

}  // namespace meshseq
