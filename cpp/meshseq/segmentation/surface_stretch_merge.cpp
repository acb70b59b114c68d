#include "meshseq/segmentation/surface_stretch_merge.h"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "meshseq/matching/projection.h"
#include "meshseq/parallel.h"
#include "meshseq/segmentation/sequence_stretch_merge.h"
#include "meshseq/segmentation/surface_kinds.h"

namespace meshseq {

SurfaceStretchMerge::SurfaceStretchMerge(const Adjacency& adj, std::vector<int> labels,
                                         const std::map<int, ClusterKind>& kind_of,
                                         const std::vector<Eigen::Vector3d>& X0, int frames)
    : labels_(std::move(labels)) {
  if (labels_.size() != X0.size()) throw std::invalid_argument("SurfaceStretchMerge: one label per frame-0 vertex");
  std::map<int, std::vector<int>> members;
  for (std::size_t v = 0; v < labels_.size(); ++v) members[labels_[v]].push_back(static_cast<int>(v));
  const auto kind = [&](int id) {
    const auto k = kind_of.find(id);
    return k == kind_of.end() ? ClusterKind::rigid : k->second;
  };
  for (auto [a, b] : adjacent_label_pairs(adj, labels_)) {
    if (kind(a) == kind(b)) continue;
    if (kind(b) == ClusterKind::stretched) std::swap(a, b);
    if (kind(a) != ClusterKind::stretched || kind(b) != ClusterKind::rigid) continue;
    std::vector<int> both = members[a];
    both.insert(both.end(), members[b].begin(), members[b].end());
    std::sort(both.begin(), both.end());
    for (const int id : {a, b})
      if (!own_.count(id))
        own_.emplace(id, Own{kind(id), static_cast<double>(members[id].size()),
                             ClusterSample(members[id], X0, SurfaceKinds::kMaxPoints)});
    pairs_.push_back(Pair{a, b, ClusterSample(both, X0, SurfaceKinds::kMaxPoints)});
  }
  if (!pairs_.empty()) frames_ = SurfaceKinds::spread_frames(frames);
}

void SurfaceStretchMerge::add_frame(const std::vector<Eigen::Vector3d>& Xf, const TriangleMesh& mesh) {
  if (Xf.size() != labels_.size()) throw std::invalid_argument("SurfaceStretchMerge: one position per frame-0 vertex");
  if (pairs_.empty()) return;
  ++added_;
  const SurfaceQueries surface(mesh);
  std::vector<Own*> clusters;
  for (auto& [id, o] : own_) clusters.push_back(&o);
  parallel_for(clusters.size(), [&](std::size_t i) {
    Own& o = *clusters[i];
    const bool stretched = o.kind == ClusterKind::stretched;
    const auto fit = o.sample.fit_onto(surface, Xf, stretched);
    o.mse = stretched ? fit.stretch.mse : fit.rigid.mse;
  });
  parallel_for(pairs_.size(), [&](std::size_t i) {
    Pair& p = pairs_[i];
    const Own& a = own_.at(p.stretched);
    const Own& b = own_.at(p.rigid);
    p.own += (a.n * a.mse + b.n * b.mse) / (a.n + b.n);
    p.joint += p.both.fit_onto(surface, Xf, true).stretch.mse;
  });
}

std::vector<Merge> SurfaceStretchMerge::merge() {
  std::vector<Merge> done;
  if (added_ == 0) return done;
  std::vector<std::pair<double, const Pair*>> fits;
  for (const auto& p : pairs_)
    if (p.own > 0.0 && p.joint <= kStretchMergeFit * p.own) fits.emplace_back(p.joint / p.own, &p);
  std::sort(fits.begin(), fits.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::set<int> taken;
  for (const auto& [fit, p] : fits) {
    if (taken.count(p->stretched) || taken.count(p->rigid)) continue;
    taken.insert(p->stretched);
    taken.insert(p->rigid);
    for (int& l : labels_)
      if (l == p->rigid) l = p->stretched;
    done.push_back(Merge{p->rigid, p->stretched, fit, "surfaces"});
  }
  return done;
}

}  // namespace meshseq
