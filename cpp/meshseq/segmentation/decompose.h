// decompose: split a region into static, stretched and rigid pieces over one frame step
// (paper 4.4 for the whole mesh at the first step, 4.5 for a cluster that no longer
// holds at a later step).
//
// Inputs  adj (frame-0 adjacency), region (frame-0 vertices), P (X and Y at this step),
//         p (t_static, t_transf, error, neighbours)
// Output  pieces covering region, each connected on the mesh:
//   1. static:    connected components of vertices whose displacement is below t_static;
//   2. rigid and stretched: grow_clusters on the rest of the region;
//   3. stretched: adjacent pieces that one uniaxial stretch explains and no rigid
//                 motion does, merged (merge_into_stretched).
//   4. a rigid piece that a stretch fits far better competes for its boundary as a
//      stretch and keeps that kind if it passes (promote_stretched).
// Small pieces are not merged here: the segmenter merges them with every neighbour in
// view, inside the region or not.
#pragma once
#include <vector>

#include "meshseq/segmentation/cluster_merging.h"

namespace meshseq {

std::vector<Piece> decompose(const Adjacency& adj, const std::vector<int>& region, const StepPoints& P,
                             const Params& p);

void promote_stretched(const Adjacency& adj, std::vector<Piece>& pieces, const StepPoints& P, const Params& p);

// Connected components of the vertices of `subset` on the mesh.
std::vector<std::vector<int>> connected_components(const Adjacency& adj, const std::vector<int>& subset);

}  // namespace meshseq
