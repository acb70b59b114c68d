// SequenceRelaxation: after the last step, the boundaries of the final clusters move to where
// the whole sequence puts them.
//
// Per step, a vertex near a joint moves so little that either side explains it (paper 5.2,
// Fig. 9: boundaries "around, a little bit after or before" the joint). Over the sequence the
// motions of the two sides drift apart, so the motion of each cluster from frame 0 to every
// frame f (by its kind's model: identity, rigid or uniaxial stretch) tells them apart.
//
// Construction  adj (frame-0 adjacency), labels (final cluster of every frame-0 vertex),
//               kind_of (cluster id -> kind), X0 (frame-0 positions).
// A round is one pass over frames 1 .. N-1:
//   add_frame(Xf)  fits every cluster's motion frame 0 -> f, then adds, for every vertex within
//              `band` rings of a boundary, its squared residual under the motion of every
//              cluster within `band` rings of it;
//   end_round()  reassigns in memory: a vertex takes an adjacent cluster whose total is lower
//              than its own by more than 1e-9 of it, repeatedly, while anything moves; pieces
//              cut off from their cluster rejoin the neighbour they share most edges with.
//              Returns the number of vertices that changed cluster.
// Xf are the positions at frame f of the frame-0 vertices (tracked positions for a registered
// sequence). Memory: the band's scores (one frame's motions at a time).
#pragma once
#include <map>
#include <vector>

#include "meshseq/fit/centred_points.h"
#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_kind.h"

namespace meshseq {

class SequenceRelaxation {
 public:
  SequenceRelaxation(const Adjacency& adj, std::vector<int> labels, std::map<int, ClusterKind> kind_of,
                     const std::vector<Eigen::Vector3d>& X0, int band = 3);
  void add_frame(const std::vector<Eigen::Vector3d>& Xf);
  std::size_t end_round();
  const std::vector<int>& labels() const { return labels_; }

 private:
  Adjacency adj_;  // a copy: the relaxation may outlive the caller's
  std::vector<int> labels_;
  std::map<int, ClusterKind> kind_of_;
  CentredPoints frame0_;  // frame-0 positions, the reference of every fit
  int band_;
  std::vector<int> band_vertices_;
  std::vector<std::vector<std::pair<int, double>>> costs_;  // per band vertex: (cluster, total)
  void prepare_band();
};

}  // namespace meshseq
