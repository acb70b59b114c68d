// Merging of adjacent clusters over one frame step.
//
// merge_adjacent_clusters(adj, clusters, P, p, kind)
//   Greedy union of adjacent clusters, cheapest union first (Ward's criterion: the
//   increase in squared residual of the union's fit over the two clusters' own fits, from
//   additive sums, O(1) a pair), while the union's motion of `kind` (rigid) maps every
//   point of the union within p.t_transf. Returns the merged clusters.
//
// merge_into_stretched(adj, pieces, P, p)
//   Unions of adjacent rigid or stretched pieces that one uniaxial stretch explains
//   within t_transf while no rigid motion does (method notes: a translating or rotating
//   part is never stretched), cheapest first by the same criterion. A uniformly stretched part that rigid growing cut into
//   slices comes back as one stretched piece.
#pragma once
#include <vector>

#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_kind.h"
#include "meshseq/segmentation/params.h"

namespace meshseq {

struct Piece {
  std::vector<int> members;
  ClusterKind kind = ClusterKind::rigid;
};

std::vector<std::vector<int>> merge_adjacent_clusters(const Adjacency& adj, std::vector<std::vector<int>> clusters,
                                                      const StepPoints& P, const Params& p, ClusterKind kind);

std::vector<Piece> merge_into_stretched(const Adjacency& adj, std::vector<Piece> pieces, const StepPoints& P,
                                        const Params& p);

// Whether the stretch explains the motion rather than squeezing a borderline rigid
// residual under t_transf with its extra freedom: its RMS residual is at most half the
// rigid fit's (noise alone leaves both equal; docs/method.md, "Stretched").
bool stretch_explains(const Motion& stretch, const Motion& rigid, const FitSums& S);

// Whether a region moves as one uniaxial stretch and not as one rigid motion, by E_T: the
// stretch explains it (stretch_explains), fits within t_transf, and the rigid fit does not.
bool is_stretched(const std::vector<int>& members, const FitSums& S, const StepPoints& P, const Params& p,
                  ErrorType e);

}  // namespace meshseq
