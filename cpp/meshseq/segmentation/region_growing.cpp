#include "meshseq/segmentation/region_growing.h"

#include <algorithm>
#include <numeric>
#include <queue>
#include <unordered_map>


namespace meshseq {

namespace {

// The vertex and its n nearest neighbours (by distance at frame i) inside the region, appended
// to `ext`; `cand` is scratch space.
void extended_of(int v, const Adjacency& adj, const std::vector<char>& in_region, const StepPoints& P, int n,
                 std::vector<std::pair<double, int>>& cand, std::vector<int>& ext) {
  cand.clear();
  for (int u : adj.neighbours(v))
    if (in_region[u]) cand.emplace_back((P.X[u] - P.X[v]).squaredNorm(), u);
  const std::size_t keep = std::min<std::size_t>(cand.size(), static_cast<std::size_t>(std::max(n, 0)));
  std::partial_sort(cand.begin(), cand.begin() + keep, cand.end());
  ext.push_back(v);
  for (std::size_t k = 0; k < keep; ++k) ext.push_back(cand[k].second);
}

}  // namespace

std::vector<Piece> grow_clusters(const Adjacency& adj, const std::vector<int>& region, const StepPoints& P,
                                 const Params& p) {
  const std::size_t n = adj.size();
  std::vector<char> in_region(n, 0);
  for (int v : region) in_region[v] = 1;

  // Seed scores: E_T of the rigid fit of each vertex's extended cluster. The extended clusters
  // lie one after the other in one array (one allocation per vertex took a fifth of the
  // growing): seed k's is ext_all[ext_at[k] .. ext_at[k + 1]), a range of vertex ids.
  std::vector<std::pair<double, int>> seeds;
  seeds.reserve(region.size());
  std::vector<int> ext_all;
  std::vector<std::size_t> ext_at{0};
  ext_at.reserve(region.size() + 1);
  std::vector<std::pair<double, int>> cand;
  for (std::size_t k = 0; k < region.size(); ++k) {
    extended_of(region[k], adj, in_region, P, p.neighbours, cand, ext_all);
    ext_at.push_back(ext_all.size());
  }
  auto seed_ext = [&](std::size_t k) {
    return Adjacency::Range{ext_all.data() + ext_at[k], ext_all.data() + ext_at[k + 1]};
  };
  for (std::size_t k = 0; k < region.size(); ++k) {
    const Motion m = fit_rigid(sums_of(seed_ext(k), P));
    seeds.emplace_back(residual_stats(m, seed_ext(k), P.X, P.Y).error(p.error), static_cast<int>(k));
  }
  std::sort(seeds.begin(), seeds.end());

  std::vector<int> label(n, -1);
  std::vector<int> frontier_stamp(n, -1);
  std::vector<std::vector<int>> clusters;
  std::vector<std::vector<int>> stretched;
  using Entry = std::pair<double, int>;  // residual, vertex

  for (const auto& seed : seeds) {
    const int s = region[seed.second];
    if (label[s] != -1) continue;
    const int cid = static_cast<int>(clusters.size());
    clusters.emplace_back();
    std::vector<int>& members = clusters.back();
    FitSums sums;
    Motion m = fit_rigid(sums_of(seed_ext(seed.second), P));
    ClusterKind model = ClusterKind::rigid;
    std::size_t fitted_size = 0;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
    std::vector<int> frontier;

    auto add_member = [&](int v) {
      label[v] = cid;
      members.push_back(v);
      sums.add(P.X[v], P.Y[v]);
      for (int u : adj.neighbours(v))
        if (in_region[u] && label[u] == -1 && frontier_stamp[u] != cid) {
          frontier_stamp[u] = cid;
          frontier.push_back(u);
          heap.emplace((m.apply(P.X[u]) - P.Y[u]).norm(), u);
        }
    };
    auto refit = [&]() {
      // The extended cluster stands in for the cluster until the cluster alone is enough.
      m = members.size() >= 4 ? fit_motion(model, sums) : fit_rigid(sums_of(seed_ext(seed.second), P));
      fitted_size = members.size();
      decltype(heap) fresh;
      std::vector<int> still;
      for (int u : frontier)
        if (label[u] == -1) {
          still.push_back(u);
          fresh.emplace((m.apply(P.X[u]) - P.Y[u]).norm(), u);
        }
      frontier.swap(still);
      heap.swap(fresh);
    };

    add_member(s);
    std::size_t rigid_size = 0;  // members when the growth switched to the stretch model
    while (true) {
      while (!heap.empty() && label[heap.top().second] != -1) heap.pop();
      if (heap.empty() || heap.top().first > p.t_transf) {
        if (fitted_size != members.size()) {
          refit();
          continue;
        }
        if (model == ClusterKind::rigid && members.size() >= 8 && !heap.empty()) {
          model = ClusterKind::stretched;  // blocked as rigid: does a stretch carry it on?
          rigid_size = members.size();
          refit();
          continue;
        }
        break;
      }
      const int v = heap.top().second;
      heap.pop();
      add_member(v);
      if (members.size() * 4 >= fitted_size * 5 || members.size() < 8) refit();
    }
    if (model == ClusterKind::stretched) {
      if (members.size() > rigid_size && is_stretched(members, sums, P, p, ErrorType::max)) {
        stretched.push_back(std::move(members));
        clusters.pop_back();
        for (int v : stretched.back()) label[v] = -2;  // taken, by a stretched cluster
      } else {
        for (std::size_t k = rigid_size; k < members.size(); ++k) label[members[k]] = -1;
        members.resize(rigid_size);
      }
    }
  }

  std::vector<Piece> pieces;
  for (auto& c : merge_adjacent_clusters(adj, std::move(clusters), P, p, ClusterKind::rigid))
    pieces.push_back(Piece{std::move(c), ClusterKind::rigid});
  for (auto& c : stretched) pieces.push_back(Piece{std::move(c), ClusterKind::stretched});
  return pieces;
}

}  // namespace meshseq
