#include "meshseq/segmentation/surface_relaxation.h"

#include <algorithm>
#include <limits>
#include <set>
#include <stdexcept>

#include "meshseq/matching/projection.h"
#include "meshseq/segmentation/boundary_relaxation.h"

namespace meshseq {

SurfaceRelaxation::SurfaceRelaxation(const Adjacency& adj, const std::vector<int>& labels,
                                     const std::map<int, ClusterKind>& kind_of, const std::vector<Eigen::Vector3d>& X0,
                                     int band, std::size_t min_size)
    : adj_(adj), labels_(labels), X0_(X0), poses_(labels, kind_of, X0), band_(band), min_size_(min_size),
      slot_(labels.size(), -1) {
  if (adj.size() != labels.size()) throw std::invalid_argument("SurfaceRelaxation: one label per frame-0 vertex");
  const auto near = clusters_within(adj, labels, band + kSmoothRings);
  for (std::size_t v = 0; v < near.size(); ++v) {
    if (near[v].size() < 2) continue;
    slot_[v] = static_cast<int>(scored_.size());
    scored_.push_back(static_cast<int>(v));
    std::vector<std::pair<int, double>> c;
    for (int l : near[v]) c.emplace_back(l, 0.0);
    costs_.push_back(std::move(c));
  }
}

void SurfaceRelaxation::add_frame(const std::vector<Eigen::Vector3d>& Xf, const TriangleMesh& mesh) {
  if (Xf.size() != labels_.size()) throw std::invalid_argument("SurfaceRelaxation: one position per frame-0 vertex");
  if (scored_.empty()) return;
  const SurfaceQueries surface(mesh);  // one tree for the poses and the costs
  const auto frame = poses_.at(mesh, surface, Xf);
  // Every scored vertex under every cluster near it, in one batch of queries; a vertex near a
  // cluster whose pose is not kept at this frame is not judged on it.
  std::vector<char> judged(scored_.size(), 1);
  std::vector<Eigen::Vector3d> Q;
  for (std::size_t k = 0; k < scored_.size(); ++k) {
    for (const auto& [id, cost] : costs_[k]) judged[k] = judged[k] && frame.pose.at(id).kept;
    if (judged[k])
      for (const auto& [id, cost] : costs_[k]) Q.push_back(frame.pose.at(id).motion.apply(X0_[scored_[k]]));
  }
  const ClosestPoints near = surface.closest(Q);
  std::size_t q = 0;
  for (std::size_t k = 0; k < scored_.size(); ++k) {
    if (!judged[k]) continue;
    for (auto& [id, cost] : costs_[k]) {
      cost += (Q[q] - near.points[q]).squaredNorm();
      ++q;
    }
  }
}

std::size_t SurfaceRelaxation::end() {
  const std::size_t n = labels_.size();
  const auto candidates = clusters_within(adj_, labels_, band_);
  auto cost = [&](int u, int id) {
    for (const auto& [l, c] : costs_[slot_[u]])
      if (l == id) return c;
    throw std::logic_error("SurfaceRelaxation: a cluster not scored near a vertex");
  };
  std::vector<int> next = labels_;
  std::vector<int> ball, seen(n, -1);
  std::vector<int> elsewhere(n, -1);  // the best cluster other than its own near each vertex
  std::map<int, std::pair<double, double>> costs;  // per cluster: summed costs under its own and the best other
  dissolved_.clear();
  for (std::size_t v = 0; v < n; ++v) {
    if (candidates[v].size() < 2) continue;
    // The 2-ring of v, each vertex once (every one is scored: within band + 2 of a boundary).
    ball.assign(1, static_cast<int>(v));
    seen[v] = static_cast<int>(v);
    for (std::size_t b = 0, ring_end = 1, ring = 0; ring < static_cast<std::size_t>(kSmoothRings); ++ring) {
      for (; b < ring_end; ++b)
        for (int u : adj_.neighbours(ball[b]))
          if (seen[u] != static_cast<int>(v)) {
            seen[u] = static_cast<int>(v);
            ball.push_back(u);
          }
      ring_end = ball.size();
    }
    auto summed = [&](int id) {
      double s = 0.0;
      for (int u : ball) s += cost(u, id);
      return s;
    };
    const double own_c = summed(labels_[v]);
    int best = labels_[v], other = -1;
    double best_c = own_c, other_c = std::numeric_limits<double>::infinity();
    for (int id : candidates[v]) {
      if (id == labels_[v]) continue;
      const double c = summed(id);
      if (c < other_c) {
        other = id;
        other_c = c;
      }
    }
    if (other_c < best_c) best = other;
    next[v] = best;
    elsewhere[v] = other;
    auto& [own_sum, other_sum] = costs[labels_[v]];
    own_sum += own_c;
    other_sum += other_c;
  }
  // The min_cluster rule: a cluster that would end under min_size keeps the vertices it loses;
  // unless its neighbours' motions carry its vertices onto the surfaces better than its own
  // (summed over its vertices near a boundary): then it is no part but a slice between them.
  if (min_size_ > 0) {
    std::map<int, std::size_t> kept;
    for (std::size_t v = 0; v < n; ++v) ++kept[next[v]];
    std::set<int> gone;
    for (const auto& [id, c] : costs)
      if (kept[id] < min_size_ && c.second < c.first) gone.insert(id);
    for (std::size_t v = 0; v < n; ++v) {
      if (gone.count(labels_[v]))
        next[v] = elsewhere[v] >= 0 && !gone.count(elsewhere[v]) ? elsewhere[v] : labels_[v];
      else if (next[v] != labels_[v] && kept[labels_[v]] < min_size_)
        next[v] = labels_[v];
    }
    // What is left of a slice (its vertices farther than band rings from its boundaries, and any
    // vertex the costs gave it) takes the cluster most of its neighbours hold, ring by ring
    // inwards; one with no neighbour to take it from stays as it was.
    if (!gone.empty()) {
      const std::vector<int> left = next;
      for (int& l : next)
        if (gone.count(l)) l = -1;
      grow_labels(adj_, next);
      for (std::size_t v = 0; v < n; ++v)
        if (next[v] < 0) next[v] = left[v];
    }
    // Each slice as a merge into the cluster that took most of it; its ratio: the costs under
    // the neighbours' motions over those under its own (< 1).
    for (int id : gone) {
      std::map<int, int> took;
      for (std::size_t v = 0; v < n; ++v)
        if (labels_[v] == id) ++took[next[v]];
      dissolved_.push_back(Merge{id, majority(took), costs[id].second / costs[id].first, "surfaces"});
    }
  }
  const std::vector<int> changed = changed_labels(labels_, next);
  if (!changed.empty()) reconnect(adj_, next, changed, [](int, const std::vector<int>&) { return true; });
  std::size_t count = 0;
  for (std::size_t v = 0; v < n; ++v) count += next[v] != labels_[v];
  labels_.swap(next);
  return count;
}

}  // namespace meshseq
