#include "meshseq/segmentation/decompose.h"

#include <algorithm>

#include "meshseq/segmentation/boundary_relaxation.h"
#include "meshseq/segmentation/region_growing.h"

namespace meshseq {

std::vector<std::vector<int>> connected_components(const Adjacency& adj, const std::vector<int>& subset) {
  std::vector<int> state(adj.size(), 0);  // 0 outside, 1 unvisited, 2 visited
  for (int v : subset) state[v] = 1;
  std::vector<std::vector<int>> comps;
  std::vector<int> stack;
  for (int s : subset) {
    if (state[s] != 1) continue;
    comps.emplace_back();
    state[s] = 2;
    stack.push_back(s);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      comps.back().push_back(v);
      for (int u : adj.neighbours(v))
        if (state[u] == 1) {
          state[u] = 2;
          stack.push_back(u);
        }
    }
  }
  return comps;
}

std::vector<Piece> decompose(const Adjacency& adj, const std::vector<int>& region, const StepPoints& P,
                             const Params& p) {
  std::vector<int> still, moving;
  for (int v : region) ((P.Y[v] - P.X[v]).norm() < p.t_static ? still : moving).push_back(v);
  std::vector<Piece> pieces;
  for (auto& c : connected_components(adj, still)) pieces.push_back(Piece{std::move(c), ClusterKind::static_});
  if (moving.empty()) return pieces;
  for (auto& pc : grow_clusters(adj, moving, P, p)) pieces.push_back(std::move(pc));
  pieces = merge_into_stretched(adj, std::move(pieces), P, p);
  promote_stretched(adj, pieces, P, p);
  return pieces;
}

// A rigid piece that a stretch explains (stretch_explains) may be a slice
// of a stretched part whose ends other clusters took first. It competes for its boundary
// as a stretch (relax_boundaries); it stays stretched if the region it ends with passes
// is_stretched, and everything is undone otherwise.
void promote_stretched(const Adjacency& adj, std::vector<Piece>& pieces, const StepPoints& P, const Params& p) {
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    if (pieces[k].kind != ClusterKind::rigid || pieces[k].members.size() < 8) continue;
    const FitSums S = sums_of(pieces[k].members, P);
    if (!stretch_explains(fit_stretch(S), fit_rigid(S), S)) continue;
    std::vector<int> label(adj.size(), -1);
    std::vector<ClusterKind> kinds(pieces.size());
    std::vector<char> active(pieces.size(), 0);
    for (std::size_t j = 0; j < pieces.size(); ++j) {
      kinds[j] = pieces[j].kind;
      for (int v : pieces[j].members) label[v] = static_cast<int>(j);
    }
    kinds[k] = ClusterKind::stretched;
    active[k] = 1;
    if (relax_boundaries(adj, P, label, kinds, active, p.t_static) == 0) continue;
    std::vector<int> grown;
    for (std::size_t v = 0; v < label.size(); ++v)
      if (label[v] == static_cast<int>(k)) grown.push_back(static_cast<int>(v));
    if (!is_stretched(grown, sums_of(grown, P), P, p, ErrorType::max)) continue;
    for (auto& pc : pieces) pc.members.clear();
    for (std::size_t v = 0; v < label.size(); ++v)
      if (label[v] >= 0) pieces[label[v]].members.push_back(static_cast<int>(v));
    pieces[k].kind = ClusterKind::stretched;
    pieces.erase(std::remove_if(pieces.begin(), pieces.end(), [](const Piece& pc) { return pc.members.empty(); }),
                 pieces.end());
    k = static_cast<std::size_t>(-1);  // pieces changed: look again from the start
  }
}

}  // namespace meshseq
