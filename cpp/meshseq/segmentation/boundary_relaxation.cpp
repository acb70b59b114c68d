#include "meshseq/segmentation/boundary_relaxation.h"

#include <algorithm>
#include <map>

#include "meshseq/segmentation/decompose.h"

namespace meshseq {

void reconnect(const Adjacency& adj, std::vector<int>& label, const std::vector<int>& clusters,
               const std::function<bool(int, const std::vector<int>&)>& allowed) {
  for (int s : clusters) {
    std::vector<int> members;
    for (std::size_t v = 0; v < label.size(); ++v)
      if (label[v] == s) members.push_back(static_cast<int>(v));
    auto comps = connected_components(adj, members);
    if (comps.size() <= 1) continue;
    std::size_t big = 0;
    for (std::size_t k = 1; k < comps.size(); ++k)
      if (comps[k].size() > comps[big].size()) big = k;
    for (std::size_t k = 0; k < comps.size(); ++k) {
      if (k == big) continue;
      std::map<int, int> shared;
      for (int v : comps[k])
        for (int u : adj.neighbours(v))
          if (label[u] >= 0 && label[u] != s && allowed(label[u], comps[k])) ++shared[label[u]];
      if (shared.empty()) continue;
      const int to = majority(shared);
      for (int v : comps[k]) label[v] = to;
    }
  }
}

int majority(const std::map<int, int>& counts) {
  int best = -1, best_n = 0;
  for (const auto& [label, n] : counts)
    if (n > best_n) {
      best = label;
      best_n = n;
    }
  return best;
}

std::size_t grow_labels(const Adjacency& adj, std::vector<int>& label) {
  const std::size_t n = label.size();
  std::vector<int> wave;
  for (std::size_t b = 0; b < n; ++b)
    if (label[b] < 0)
      for (int u : adj.neighbours(static_cast<int>(b)))
        if (label[u] >= 0) {
          wave.push_back(static_cast<int>(b));
          break;
        }
  std::size_t grown = 0;
  std::vector<char> queued(n, 0);
  while (!wave.empty()) {
    std::vector<std::pair<int, int>> decided;
    for (int b : wave) {
      std::map<int, int> counts;
      for (int u : adj.neighbours(b))
        if (label[u] >= 0) ++counts[label[u]];
      if (!counts.empty()) decided.emplace_back(b, majority(counts));
    }
    std::vector<int> next;
    for (const auto& [b, l] : decided) label[b] = l;
    grown += decided.size();
    for (const auto& [b, l] : decided)
      for (int u : adj.neighbours(b))
        if (label[u] < 0 && !queued[u]) {
          queued[u] = 1;
          next.push_back(u);
        }
    for (int u : next) queued[u] = 0;
    wave.swap(next);
  }
  return grown;
}

std::vector<int> changed_labels(const std::vector<int>& before, const std::vector<int>& after) {
  std::vector<int> changed;
  for (std::size_t v = 0; v < after.size(); ++v)
    if (after[v] != before[v]) {
      changed.push_back(after[v]);
      changed.push_back(before[v]);
    }
  std::sort(changed.begin(), changed.end());
  changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
  return changed;
}

std::size_t relax_boundaries(const Adjacency& adj, const StepPoints& P, std::vector<int>& label,
                             const std::vector<ClusterKind>& kinds, const std::vector<char>& active, double t_static,
                             int rounds) {
  const std::size_t n = adj.size(), slots = kinds.size();
  std::size_t moved_total = 0;
  std::vector<char> touched_slot(slots, 0);
  for (int r = 0; r < rounds; ++r) {
    std::vector<FitSums> sums(slots);
    for (std::size_t v = 0; v < n; ++v)
      if (label[v] >= 0) sums[label[v]].add(P.X[v], P.Y[v]);
    std::vector<Motion> motion(slots);
    for (std::size_t s = 0; s < slots; ++s) motion[s] = fit_motion(kinds[s], sums[s]);
    std::vector<int> next = label;
    std::size_t moved = 0;
    for (std::size_t v = 0; v < n; ++v) {
      const int own = label[v];
      if (own < 0) continue;
      // Its own residual and whether it is still, once a neighbour of another cluster asks
      // (most vertices have none).
      int still = -1;
      int best = own;
      double best_r = -1.0;
      for (int u : adj.neighbours(static_cast<int>(v))) {
        const int c = label[u];
        if (c < 0 || c == own || c == best || !(active[c] || active[own])) continue;
        if (kinds[c] == ClusterKind::static_) {
          if (still < 0) still = (P.Y[v] - P.X[v]).norm() < t_static;
          if (!still) continue;
        }
        if (best_r < 0.0) best_r = (motion[own].apply(P.X[v]) - P.Y[v]).norm();
        const double rc = (motion[c].apply(P.X[v]) - P.Y[v]).norm();
        if (rc < best_r) {
          best_r = rc;
          best = c;
        }
      }
      if (best != own && sums[own].n > 1) {
        next[v] = best;
        ++moved;
        touched_slot[own] = touched_slot[best] = 1;
      }
    }
    label.swap(next);
    moved_total += moved;
    if (!moved) break;
  }
  std::vector<int> changed;
  for (std::size_t s = 0; s < slots; ++s)
    if (touched_slot[s]) changed.push_back(static_cast<int>(s));
  // A static cluster takes a cut-off piece only if the piece is still.
  const auto allowed = [&](int target, const std::vector<int>& piece) {
    if (kinds[target] != ClusterKind::static_) return true;
    for (int v : piece)
      if ((P.Y[v] - P.X[v]).norm() >= t_static) return false;
    return true;
  };
  if (!changed.empty()) reconnect(adj, label, changed, allowed);
  return moved_total;
}

}  // namespace meshseq
