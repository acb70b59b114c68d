#include "meshseq/segmentation/sequence_relaxation.h"

#include <algorithm>
#include <limits>
#include <set>
#include <stdexcept>

#include "meshseq/segmentation/boundary_relaxation.h"

namespace meshseq {

SequenceRelaxation::SequenceRelaxation(const Adjacency& adj, std::vector<int> labels,
                                       std::map<int, ClusterKind> kind_of, const std::vector<Eigen::Vector3d>& X0,
                                       int band, std::size_t min_size)
    : adj_(adj), labels_(std::move(labels)), kind_of_(std::move(kind_of)), frame0_(X0), band_(band),
      min_size_(min_size) {
  prepare_band();
}

// The vertices within band_ rings of a boundary, each with the clusters within band_ rings.
void SequenceRelaxation::prepare_band() {
  const std::vector<std::vector<int>> near = clusters_within(adj_, labels_, band_);
  slots_ = LabelSlots(labels_);
  band_vertices_.clear();
  costs_.clear();
  cost_slots_.clear();
  for (std::size_t v = 0; v < near.size(); ++v) {
    if (near[v].size() < 2) continue;
    band_vertices_.push_back(static_cast<int>(v));
    std::vector<std::pair<int, double>> c;
    std::vector<int> cs;
    for (int l : near[v]) {
      c.emplace_back(l, 0.0);
      cs.push_back(slots_.of(l));
    }
    costs_.push_back(std::move(c));
    cost_slots_.push_back(std::move(cs));
  }
}

void SequenceRelaxation::add_frame(const std::vector<Eigen::Vector3d>& Xf) { add(frame0_, Xf); }

void SequenceRelaxation::add_pair(const std::vector<Eigen::Vector3d>& A, const std::vector<Eigen::Vector3d>& B) {
  if (A.size() != labels_.size()) throw std::invalid_argument("SequenceRelaxation: one position per frame-0 vertex");
  add(CentredPoints(A), B);
}

// Every cluster's motion from `from` to `to` (both in from's reference), and the band's costs.
void SequenceRelaxation::add(const CentredPoints& from, const std::vector<Eigen::Vector3d>& to) {
  if (to.size() != labels_.size()) throw std::invalid_argument("SequenceRelaxation: one position per frame-0 vertex");
  const std::vector<FitSums> sums =
      sums_by_label(slots_, [&](std::size_t v) { return from.points[v]; }, [&](std::size_t v) { return from(to[v]); });
  std::vector<Motion> m(sums.size());
  for (std::size_t j = 0; j < sums.size(); ++j) {
    const auto k = kind_of_.find(slots_.ids[j]);
    m[j] = fit_motion(k == kind_of_.end() ? ClusterKind::rigid : k->second, sums[j]);
  }
  for (std::size_t k = 0; k < band_vertices_.size(); ++k) {
    const int v = band_vertices_[k];
    const Eigen::Vector3d y = from(to[v]);
    for (std::size_t j = 0; j < costs_[k].size(); ++j)
      costs_[k][j].second += (m[cost_slots_[k][j]].apply(from.points[v]) - y).squaredNorm();
  }
}

// Vertex -> its index among the band's vertices (-1 outside the band).
std::vector<int> SequenceRelaxation::band_slots() const {
  std::vector<int> slot(labels_.size(), -1);
  for (std::size_t k = 0; k < band_vertices_.size(); ++k) slot[band_vertices_[k]] = static_cast<int>(k);
  return slot;
}

// The summed squared residual of band vertex v (slot[v] >= 0 or not scored) under cluster id's
// motions, or `missing` when that cluster was not scored for it.
double SequenceRelaxation::band_cost(const std::vector<int>& slot, int v, int id, double missing) const {
  if (slot[v] >= 0)
    for (const auto& [l, c] : costs_[slot[v]])
      if (l == id) return c;
  return missing;
}

std::size_t SequenceRelaxation::end_round() {
  const std::vector<int> slot = band_slots();
  auto cost = [&](int v, int id) { return band_cost(slot, v, id, -1.0); };
  const std::vector<int> before = labels_;
  // A cluster of at least min_size does not give vertices away below it (the min_cluster rule).
  std::map<int, std::size_t> size;
  for (int l : labels_) ++size[l];
  for (bool moved = true; moved;) {
    moved = false;
    for (int v : band_vertices_) {
      if (size[labels_[v]] <= min_size_ && min_size_ > 0) continue;
      const double own = cost(v, labels_[v]);
      int best = labels_[v];
      double best_c = own;
      for (int u : adj_.neighbours(v)) {
        const int l = labels_[u];
        if (l == best) continue;
        const double c = cost(v, l);
        if (c >= 0.0 && c < best_c - 1e-9 * own) {
          best = l;
          best_c = c;
        }
      }
      if (best != labels_[v]) {
        --size[labels_[v]];
        ++size[best];
        labels_[v] = best;
        moved = true;
      }
    }
  }
  const std::vector<int> changed = changed_labels(before, labels_);
  if (!changed.empty()) reconnect(adj_, labels_, changed, [](int, const std::vector<int>&) { return true; });
  if (!changed.empty()) dissolve_shrunk(before);
  std::size_t count = 0;
  for (std::size_t v = 0; v < labels_.size(); ++v) count += labels_[v] != before[v];
  prepare_band();
  return count;
}

// Clusters that were at least min_size before the round and are smaller now (pieces cut off by
// the reassignment rejoined other clusters) give their vertices, ring by ring from their
// border, to the adjacent kept cluster of lowest cost.
void SequenceRelaxation::dissolve_shrunk(const std::vector<int>& before) {
  std::map<int, std::size_t> was, now;
  for (int l : before) ++was[l];
  for (int l : labels_) ++now[l];
  std::set<int> gone;
  for (const auto& [id, n] : now)
    if (n < min_size_ && was[id] >= min_size_ && n < was[id]) gone.insert(id);
  if (gone.empty()) return;
  const std::vector<int> slot = band_slots();
  auto cost = [&](int v, int id) {  // not scored: any scored cluster first
    return band_cost(slot, v, id, std::numeric_limits<double>::infinity());
  };
  for (bool left = true; left;) {
    left = false;
    std::vector<std::pair<int, int>> moves;
    for (std::size_t v = 0; v < labels_.size(); ++v) {
      if (!gone.count(labels_[v])) continue;
      int best = -1;
      double best_c = 0.0;
      for (int u : adj_.neighbours(static_cast<int>(v))) {
        const int l = labels_[u];
        if (gone.count(l)) continue;
        const double c = cost(static_cast<int>(v), l);
        if (best < 0 || c < best_c) {
          best = l;
          best_c = c;
        }
      }
      if (best >= 0) moves.emplace_back(static_cast<int>(v), best);
      else left = true;
    }
    for (const auto& [v, l] : moves) labels_[v] = l;
    if (moves.empty()) break;  // a whole component of dissolved clusters: leave it
  }
}

}  // namespace meshseq
