#include "meshseq/segmentation/adjacency.h"

#include <algorithm>

namespace meshseq {

Adjacency::Adjacency(std::size_t n, const std::vector<std::array<int, 3>>& F) {
  std::vector<std::int64_t> count(n + 1, 0);
  for (const auto& f : F)
    for (int k = 0; k < 3; ++k) count[f[k] + 1] += 2;
  offsets_.assign(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) offsets_[v + 1] = offsets_[v] + count[v + 1];
  std::vector<int> raw(static_cast<std::size_t>(offsets_[n]));
  std::vector<std::int64_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (const auto& f : F)
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
      raw[fill[a]++] = b;
      raw[fill[a]++] = c;
    }
  // Sort and deduplicate each row, then compact.
  nbr_.reserve(raw.size() / 2);
  std::vector<std::int64_t> out(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) {
    auto b = raw.begin() + offsets_[v], e = raw.begin() + offsets_[v + 1];
    std::sort(b, e);
    e = std::unique(b, e);
    for (auto it = b; it != e; ++it)
      if (*it != static_cast<int>(v)) nbr_.push_back(*it);
    out[v + 1] = static_cast<std::int64_t>(nbr_.size());
  }
  offsets_ = std::move(out);
  nbr_.shrink_to_fit();
}

Adjacency::Adjacency(const TriangleMesh& m) {
  const std::size_t n = m.V.size();
  std::vector<int> order(n);
  for (std::size_t v = 0; v < n; ++v) order[v] = static_cast<int>(v);
  auto less = [&](int a, int b) {
    const Eigen::Vector3d &p = m.V[a], &q = m.V[b];
    return p.x() != q.x() ? p.x() < q.x() : p.y() != q.y() ? p.y() < q.y() : p.z() < q.z();
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return less(a, b) || (!less(b, a) && a < b); });
  std::vector<int> rep(n);  // the first vertex at each position
  bool welded = false;
  for (std::size_t k = 0; k < n; ++k) {
    const bool same = k > 0 && m.V[order[k]] == m.V[order[k - 1]];
    rep[order[k]] = same ? rep[order[k - 1]] : order[k];
    welded |= same;
  }
  if (!welded) {
    *this = Adjacency(n, m.F);
    return;
  }
  std::vector<std::array<int, 3>> F(m.F.size());
  for (std::size_t f = 0; f < F.size(); ++f)
    for (int k = 0; k < 3; ++k) F[f][k] = rep[m.F[f][k]];
  const Adjacency base(n, F);  // between the first vertices of each position
  std::vector<std::vector<int>> members(n);
  for (std::size_t v = 0; v < n; ++v) members[rep[v]].push_back(static_cast<int>(v));
  offsets_.assign(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) {
    for (int u : base.neighbours(rep[v])) nbr_.insert(nbr_.end(), members[u].begin(), members[u].end());
    offsets_[v + 1] = static_cast<std::int64_t>(nbr_.size());
  }
}

std::set<std::pair<int, int>> adjacent_label_pairs(const Adjacency& adj, const std::vector<int>& labels) {
  std::set<std::pair<int, int>> pairs;
  for (std::size_t v = 0; v < labels.size(); ++v)
    for (int u : adj.neighbours(static_cast<int>(v)))
      if (labels[u] > labels[v]) pairs.emplace(labels[v], labels[u]);
  return pairs;
}

std::vector<std::vector<int>> clusters_within(const Adjacency& adj, const std::vector<int>& labels, int rings) {
  const std::size_t n = labels.size();
  std::vector<std::vector<int>> near(n);
  for (std::size_t v = 0; v < n; ++v) near[v] = {labels[v]};
  if (rings <= 0) return near;
  // A label reaches a vertex of another one through a vertex of its own on a border (the first
  // step of a shortest path leaves its region), so a breadth-first search of `rings` steps from
  // each label's border vertices finds every vertex it reaches; the others keep their own label
  // alone. (The adjacency is symmetric.)
  std::vector<std::pair<int, int>> border;  // (label, vertex)
  for (std::size_t v = 0; v < n; ++v)
    for (int u : adj.neighbours(static_cast<int>(v)))
      if (labels[u] != labels[v]) {
        border.emplace_back(labels[v], static_cast<int>(v));
        break;
      }
  std::sort(border.begin(), border.end());
  std::vector<std::size_t> seen(n, 0);  // the search (1-based) that last reached a vertex
  std::vector<int> wave, next;
  std::size_t search = 0;
  for (std::size_t b = 0; b < border.size();) {
    const int label = border[b].first;
    ++search;
    wave.clear();
    for (; b < border.size() && border[b].first == label; ++b) {
      seen[border[b].second] = search;
      wave.push_back(border[b].second);
    }
    for (int r = 0; r < rings && !wave.empty(); ++r) {
      next.clear();
      for (int v : wave)
        for (int u : adj.neighbours(v))
          if (seen[u] != search) {
            seen[u] = search;
            next.push_back(u);
            if (labels[u] != label) near[u].push_back(label);
          }
      wave.swap(next);
    }
  }
  for (auto& s : near)
    if (s.size() > 1) std::sort(s.begin(), s.end());
  return near;
}

}  // namespace meshseq
