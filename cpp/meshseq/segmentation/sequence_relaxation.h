// SequenceRelaxation: after the last step, the boundaries of the final clusters move to where
// the whole sequence puts them.
//
// Per step, a vertex near a joint moves so little that either side explains it (paper 5.2,
// Fig. 9: boundaries "around, a little bit after or before" the joint). Over the sequence the
// motions of the two sides drift apart, so the motion of each cluster from frame 0 to every
// frame f (by its kind's model: identity, rigid or uniaxial stretch) tells them apart.
//
// Construction  adj (frame-0 adjacency), labels (final cluster of every frame-0 vertex),
//               kind_of (cluster id -> kind), X0 (frame-0 positions), band (rings around
//               the boundaries that may move), min_size (smallest cluster kept, in vertices).
// A round is one pass over frames 1 .. N-1, or over the steps:
//   add_frame(Xf)  fits every cluster's motion frame 0 -> f, then adds, for every vertex within
//              `band` rings of a boundary, its squared residual under the motion of every
//              cluster within `band` rings of it;
//   add_pair(A, B) the same for the motion A -> B of any pair of positions of the frame-0
//              vertices: a step (X, X + D) of a registered sequence, whose positions since
//              frame 0 drift with the tracking while each step's displacement does not;
//   end_round()  reassigns in memory: a vertex takes an adjacent cluster whose total is lower
//              than its own by more than 1e-9 of it, repeatedly, while anything moves; pieces
//              cut off from their cluster rejoin the neighbour they share most edges with. A
//              cluster gives no vertex away once down to min_size (the min_cluster rule); one
//              that still ends below it (cut pieces) is dissolved, its vertices going to the
//              adjacent cluster that explains them best.
//              Returns the number of vertices that changed cluster.
// Xf are the positions at frame f of the frame-0 vertices (tracked positions for a registered
// sequence). Memory: the band's scores (one frame's motions at a time).
#pragma once
#include <map>
#include <vector>

#include "meshseq/fit/centred_points.h"
#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_kind.h"
#include "meshseq/segmentation/label_slots.h"

namespace meshseq {

class SequenceRelaxation {
 public:
  SequenceRelaxation(const Adjacency& adj, std::vector<int> labels, std::map<int, ClusterKind> kind_of,
                     const std::vector<Eigen::Vector3d>& X0, int band = 3, std::size_t min_size = 0);
  void add_frame(const std::vector<Eigen::Vector3d>& Xf);
  void add_pair(const std::vector<Eigen::Vector3d>& A, const std::vector<Eigen::Vector3d>& B);
  std::size_t end_round();
  const std::vector<int>& labels() const { return labels_; }

 private:
  Adjacency adj_;  // a copy: the relaxation may outlive the caller's
  std::vector<int> labels_;
  std::map<int, ClusterKind> kind_of_;
  CentredPoints frame0_;  // frame-0 positions, the reference of every fit
  int band_;
  std::size_t min_size_;
  std::vector<int> band_vertices_;
  std::vector<std::vector<std::pair<int, double>>> costs_;  // per band vertex: (cluster, total)
  LabelSlots slots_;                            // of labels_, as prepare_band() last saw them
  std::vector<std::vector<int>> cost_slots_;    // per band vertex: the slot of each of its clusters
  void prepare_band();
  void add(const CentredPoints& from, const std::vector<Eigen::Vector3d>& to);
  void dissolve_shrunk(const std::vector<int>& before);
  std::vector<int> band_slots() const;
  double band_cost(const std::vector<int>& slot, int v, int id, double missing) const;
};

}  // namespace meshseq
