// relax_boundaries: move boundary vertices to the adjacent cluster whose motion explains
// them best, over one frame step.
//
// Inputs  adj, P (X, Y at this step), label (cluster slot of every vertex, -1 for none),
//         kinds (kind of each slot), active (slots whose boundaries may move: those made
//         or changed at this step), rounds (at most this many passes).
// Output  label, updated in place; returns the number of vertices moved.
//
// Rigid growing gives a boundary vertex to whichever cluster reaches it first within
// t_transf, so boundaries sit "around, a little bit after or before" the joint (paper 5.2,
// Fig. 9). Each pass refits every active cluster's motion (its kind's model) and hands a
// boundary vertex to the neighbouring cluster with the strictly smallest residual; after
// the passes, pieces cut off from their cluster rejoin the neighbour they share most
// edges with, so clusters stay connected. Static clusters keep the identity motion and
// take only vertices that move less than t_static.
#pragma once
#include <functional>
#include <map>
#include <vector>

#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_kind.h"

namespace meshseq {

std::size_t relax_boundaries(const Adjacency& adj, const StepPoints& P, std::vector<int>& label,
                             const std::vector<ClusterKind>& kinds, const std::vector<char>& active, double t_static,
                             int rounds = 4);

// Pieces of each cluster in `clusters` cut off from its largest part rejoin the neighbouring
// cluster they share most edges with, among those allowed(cluster, piece) accepts.
void reconnect(const Adjacency& adj, std::vector<int>& label, const std::vector<int>& clusters,
               const std::function<bool(int, const std::vector<int>&)>& allowed);

// The most frequent label of a multiset (label -> count); ties go to the smallest label; -1 when
// empty.
int majority(const std::map<int, int>& counts);

// Vertices labelled -1 take the label most frequent among their labelled neighbours, in waves
// (region growing: every vertex of a wave decides on the labels before it, so that the order of
// the vertices does not bias the vote), until no vertex can take one. Returns how many did.
std::size_t grow_labels(const Adjacency& adj, std::vector<int>& label);

// The labels, ascending and each once, that a vertex left or took between before and after.
std::vector<int> changed_labels(const std::vector<int>& before, const std::vector<int>& after);

}  // namespace meshseq
