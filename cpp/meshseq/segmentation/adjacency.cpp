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

std::set<std::pair<int, int>> adjacent_label_pairs(const Adjacency& adj, const std::vector<int>& labels) {
  std::set<std::pair<int, int>> pairs;
  for (std::size_t v = 0; v < labels.size(); ++v)
    for (int u : adj.neighbours(static_cast<int>(v)))
      if (labels[u] > labels[v]) pairs.emplace(labels[v], labels[u]);
  return pairs;
}

}  // namespace meshseq
