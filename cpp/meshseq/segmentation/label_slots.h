// LabelSlots: the labels of a labelling, each once in ascending order, and every vertex's
// label as an index into them, so that per-label data over the vertices (fit sums, motions)
// live in vectors instead of maps looked up once per vertex.
//
// LabelSlots s(labels)  s.ids: the distinct labels, ascending (a std::map's order);
//                       s.slot[v]: the index of labels[v] in s.ids; s.of(id): the index of
//                       label id (-1 when no vertex has it).
// sums_by_label(s, x, y)  one FitSums per slot: the pairs x(v) -> y(v) of its vertices (x, y
//                       functions of the vertex index v < s.slot.size()), added in vertex order:
//                       the same sums, to the last bit, as a map filled in a loop over the
//                       vertices.
#pragma once
#include <algorithm>
#include <vector>

#include "meshseq/fit/fit_sums.h"

namespace meshseq {

struct LabelSlots {
  std::vector<int> ids;
  std::vector<int> slot;

  LabelSlots() = default;  // no label
  explicit LabelSlots(const std::vector<int>& labels) : slot(labels.size()) {
    if (labels.empty()) return;
    const auto [lo, hi] = std::minmax_element(labels.begin(), labels.end());
    const long long span = static_cast<long long>(*hi) - *lo + 1;
    if (span <= 4 * static_cast<long long>(labels.size()) + 1024) {
      // Cluster ids are small: a table over their range.
      std::vector<char> present(static_cast<std::size_t>(span), 0);
      for (int l : labels) present[static_cast<std::size_t>(l - *lo)] = 1;
      std::vector<int> table(present.size(), -1);
      for (std::size_t k = 0; k < table.size(); ++k)
        if (present[k]) {
          table[k] = static_cast<int>(ids.size());
          ids.push_back(static_cast<int>(*lo + static_cast<long long>(k)));
        }
      for (std::size_t v = 0; v < labels.size(); ++v) slot[v] = table[static_cast<std::size_t>(labels[v] - *lo)];
    } else {
      ids = labels;
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
      for (std::size_t v = 0; v < labels.size(); ++v) slot[v] = of(labels[v]);
    }
  }

  int of(int id) const {
    const auto it = std::lower_bound(ids.begin(), ids.end(), id);
    return it != ids.end() && *it == id ? static_cast<int>(it - ids.begin()) : -1;
  }
};

template <class FromX, class FromY>
std::vector<FitSums> sums_by_label(const LabelSlots& s, const FromX& x, const FromY& y) {
  std::vector<FitSums> S(s.ids.size());
  for (std::size_t v = 0; v < s.slot.size(); ++v) S[s.slot[v]].add(x(v), y(v));
  return S;
}

}  // namespace meshseq
