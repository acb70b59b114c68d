#include "meshseq/output/palette.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace meshseq {

namespace {
const Rgb kKelly[20] = {{0xF3, 0xC3, 0x00}, {0x87, 0x56, 0x92}, {0xF3, 0x84, 0x00}, {0xA1, 0xCA, 0xF1},
                        {0xBE, 0x00, 0x32}, {0xC2, 0xB2, 0x80}, {0x84, 0x84, 0x82}, {0x00, 0x88, 0x56},
                        {0xE6, 0x8F, 0xAC}, {0x00, 0x67, 0xA5}, {0xF9, 0x93, 0x79}, {0x60, 0x4E, 0x97},
                        {0xF6, 0xA6, 0x00}, {0xB3, 0x44, 0x6C}, {0xDC, 0xD3, 0x00}, {0x88, 0x2D, 0x17},
                        {0x8D, 0xB6, 0x00}, {0x65, 0x45, 0x22}, {0xE2, 0x58, 0x22}, {0x2B, 0x3D, 0x26}};

}  // namespace

double colour_distance(const Rgb& a, const Rgb& b) {
  const double rm = (a[0] + b[0]) / 2.0;
  const double dr = a[0] - b[0], dg = a[1] - b[1], db = a[2] - b[2];
  return std::sqrt((2 + rm / 256) * dr * dr + 4 * dg * dg + (2 + (255 - rm) / 256) * db * db);
}

std::map<int, Rgb> cluster_palette(const Adjacency& adj, const std::vector<int>& labels) {
  std::map<int, std::size_t> size;
  std::map<int, std::set<int>> nbrs;
  for (std::size_t v = 0; v < labels.size() && v < adj.size(); ++v) {
    if (labels[v] < 0) continue;
    ++size[labels[v]];
    for (int u : adj.neighbours(static_cast<int>(v)))
      if (labels[u] >= 0 && labels[u] != labels[v]) nbrs[labels[v]].insert(labels[u]);
  }
  std::vector<int> order;
  for (const auto& [id, n] : size) order.push_back(id);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[a] > size[b]; });
  std::map<int, int> slot;
  std::vector<int> uses(20, 0);
  for (int id : order) {
    std::vector<int> taken(20, 0);
    std::vector<double> apart(20, std::numeric_limits<double>::infinity());  // to the nearest neighbour's
    for (int nb : nbrs[id])
      if (slot.count(nb)) {
        ++taken[slot[nb]];
        for (int k = 0; k < 20; ++k) apart[k] = std::min(apart[k], colour_distance(kKelly[k], kKelly[slot[nb]]));
      }
    // A colour no neighbour has and clearly apart from theirs, the least used; else the one
    // farthest from theirs; else (all twenty around) the least taken.
    int best = -1;
    for (int k = 0; k < 20; ++k)
      if (!taken[k] && apart[k] >= kClearColours && (best < 0 || uses[k] < uses[best])) best = k;
    for (int k = 0; best < 0 && k < 20; ++k)
      if (!taken[k]) {
        best = k;
        for (int j = k + 1; j < 20; ++j)
          if (!taken[j] && apart[j] > apart[best]) best = j;
      }
    if (best < 0) {
      best = 0;
      for (int k = 1; k < 20; ++k)
        if (taken[k] < taken[best] || (taken[k] == taken[best] && uses[k] < uses[best])) best = k;
    }
    slot[id] = best;
    ++uses[best];
  }
  std::map<int, Rgb> out;
  for (const auto& [id, k] : slot) out[id] = kKelly[k];
  return out;
}

}  // namespace meshseq
