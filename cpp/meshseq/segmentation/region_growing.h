// grow_clusters: rigid (and stretched) clustering of a vertex region over one frame step
// (paper 4.4, after Hoffman et al. HAWG08, as modified by the paper).
//
// Inputs
//   adj     vertex adjacency of the frame-0 mesh (n vertices)
//   region  the vertices to cluster (frame-0 indices); others are never touched
//   P       positions X at frame i and displaced points Y, indexed by vertex
//   p       t_transf (merge tolerance), error (E_T ordering), neighbours (extended cluster)
// Output
//   pieces (vertices and kind, rigid or stretched), connected on the mesh, covering region.
//
// Every vertex is scored by E_T of the rigid fit of its extended cluster (itself and its
// n nearest neighbours in the region). The best unclustered vertex seeds a cluster with
// the transform of its extended cluster; the cluster absorbs the adjacent vertex of
// smallest residual while that residual is within t_transf (the paper's maximum-distance
// test), refitting Horn's transform from additive sums each time the cluster has grown
// by a quarter. When nothing more fits, the growth tries the uniaxial stretch model on the
// cluster: if that lets it grow further and the grown region passes is_stretched, the
// cluster is stretched; otherwise it falls back to its rigid members. Then the next best
// seed starts. Finally adjacent rigid clusters whose union still fits one rigid motion
// within t_transf are merged, as the paper's cluster merges do. Cost O(n log n) for a
// region of n vertices.
#pragma once
#include <vector>

#include "meshseq/segmentation/cluster_merging.h"

namespace meshseq {

std::vector<Piece> grow_clusters(const Adjacency& adj, const std::vector<int>& region, const StepPoints& P,
                                 const Params& p);

}  // namespace meshseq
