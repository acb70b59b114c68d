// PartSplit: a part the whole sequence asks for and the steps did not see. The cluster whose
// two-way split gains most is split, when its pieces' motions since frame 0 differ by more
// than t_transf at some frame (RMS over the smaller piece, whose own fit is determined there
// even when it is thin: the per-step rule, over the sequence) and
// its gain is larger than what the cheapest merge of two adjacent moving clusters of one kind
// would lose: the new boundary must weigh more than the weakest one the steps drew.
//
// Gain and loss are in the reconstruction figure itself: the sum over frames 1 .. N-1 and
// vertices of |M_c(f)(x0) - x_f|^2, with M_c(f) the motion of c's kind (identity, rigid or
// uniaxial stretch) fitted to cluster c from frame 0 to frame f. The per-step segmentation
// cuts where a step's motion changes; a part that bends a little at every step (a skinned
// leg) stays within T_transf at each step and drifts far from its cluster over the sequence.
// On a sequence whose parts are rigid the split never pays: it only fits noise, while merging
// two parts that move differently costs their whole relative motion (docs/method.md).
//
// Construction  adj, labels, kind_of, X0 as SequenceRelaxation; next_id: the id the new piece
//               takes; min_size: the smallest piece kept (the min_cluster vertex count);
//               t_transf: the tolerance that dates the new piece (see Split::first_frame).
// A search is passes over frames 1 .. N-1 in order: add_frame(Xf) for each, then end_pass(),
// which returns true while another pass is needed. Pass 0 fits every cluster and prices every
// merge; each later pass moves the vertices of every candidate split to the side whose motion
// explains them better over the sequence (two-means on motions, from a seed ball of min_size
// vertices around the vertex the cluster explains worst), until the sides settle or after
// max_passes. Then split() is the best split if it pays (labels() then holds it applied).
#pragma once
#include <map>
#include <optional>
#include <vector>

#include "meshseq/fit/centred_points.h"
#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_kind.h"

namespace meshseq {

struct Split {
  int parent = -1;       // the cluster split ...
  int piece = -1;        // ... and the id of the piece cut from it
  int first_frame = 0;   // the step i after which the two pieces' motions since frame 0 first
                         // differ by more than t_transf (RMS over the smaller piece)
  double gain = 0.0;     // squared error removed by the split
  int weakest[2] = {-1, -1};  // the adjacent pair whose merge loses least ...
  double loss = 0.0;     // ... and what it loses: the yardstick the gain must pass
};

class PartSplit {
 public:
  PartSplit(const Adjacency& adj, std::vector<int> labels, std::map<int, ClusterKind> kind_of,
           const std::vector<Eigen::Vector3d>& X0, int next_id, std::size_t min_size, double t_transf,
           int max_passes = 10);
  void add_frame(const std::vector<Eigen::Vector3d>& Xf);
  bool end_pass();
  const std::optional<Split>& split() const { return split_; }
  const std::vector<int>& labels() const { return labels_; }

 private:
  struct Candidate {
    int cluster;
    std::vector<int> members;
    std::vector<char> side;               // per member: 1 for the piece being cut
    std::vector<double> r0, r1;           // per member: squared error under each side's motion
    std::vector<double> diff;             // per frame: RMS over the smaller side of the sides' difference
    double split_sse = 0.0;
    bool done = false;
  };
  void start_candidates();
  bool reassign(Candidate& c);
  void decide();

  Adjacency adj_;  // a copy: the search may outlive the caller's
  std::vector<int> labels_;
  std::map<int, ClusterKind> kind_of_;
  CentredPoints frame0_;  // frame-0 positions, the reference of every fit
  int next_id_;
  std::size_t min_size_;
  double t_transf_;
  int max_passes_;
  int pass_ = 0;
  std::size_t frame_ = 0;
  std::vector<std::map<int, FitSums>> sums_;  // pass 0: per frame, per cluster
  std::map<int, double> sse_;                 // pass 0: per cluster, over the sequence
  std::vector<double> residual_;              // pass 0: per vertex, under its cluster's motion
  std::vector<int> slot_;                     // per vertex: its index among its cluster's members
  std::vector<Candidate> candidates_;
  std::optional<Split> split_;
};

}  // namespace meshseq
