// SequenceKinds: after the last step, a rigid cluster that never moves, over the whole
// sequence, by more than a still vertex's error is static, and one whose motion over the
// whole sequence is a uniform stretch is stretched.
//
// Static: the rigid fit of the cluster from frame 0 to frame f moves its vertices by an RMS
// under t_static at every frame f. A still surface registered pair by pair shows its error as
// motion: with t_static at the 95th percentile of that error (a registered sequence), about one
// still vertex in twenty moves by more at a step, the steps cut the surface into rigid pieces
// that each move by about the error, and the pieces' motions composed step by step drift as
// the errors add up. Their tracked positions do not: they stay on the surface where it was,
// and a fit over the cluster averages their noise out (measured, docs/method.md).
//
// Over one step a slow stretch moves a part by about the tolerance at most: near its fixed end
// every vertex is static, the far end moves with the next part, and neither the stretch nor the
// rigid model is clearly better (the paper's "slow motions are missed"). From frame 0 to a
// later frame the stretch has added up. So for every rigid cluster the rigid and the stretch
// model (its kind's models, as the steps fit them) are fitted from frame 0 to every frame f,
// and the cluster is stretched when, as the steps' own test asks but over the sequence,
//   - the stretch explains the motion: its squared residual summed over the frames is at most
//     a quarter of the rigid fit's (the steps' model selection: half the RMS);
//   - the rigid model does not: its RMS residual exceeds t_transf at some frame.
// The stretch is not also asked to fit within t_transf at every frame: before the relaxation a
// cluster still holds a few vertices of its neighbour, which the stretch cannot follow late in
// the sequence (measured on noisy tubes). Static and stretched clusters are left as they are.
//
// Construction  labels (final cluster of every frame-0 vertex), kind_of (cluster id -> kind),
//               X0 (frame-0 positions), t_transf and t_static (input units; t_static 0: no
//               cluster is found static).
// add_frame(Xf)  the positions at frame f (f = 1 .. N-1, any order) of the frame-0 vertices.
// changes()     the rigid clusters found static, with their ratio (largest RMS displacement of
//               the rigid fit from frame 0, over t_static; < 1), and those found stretched, with
//               theirs (stretch over rigid squared residual, summed over the frames), by id.
// Memory: a cluster's tallies and its frame-0 sums; per frame, one fit's sums a cluster.
#pragma once
#include <map>
#include <vector>

#include "meshseq/fit/centred_points.h"
#include "meshseq/segmentation/cluster_kind.h"

namespace meshseq {

struct KindChange {
  int cluster;
  ClusterKind to;  // the kind over the sequence
  double ratio;    // static: largest RMS displacement of the fit over t_static (< 1);
                   // stretched: stretch over rigid squared residual, over the frames (<= 1/4)
};

class SequenceKinds {
 public:
  SequenceKinds(std::vector<int> labels, const std::map<int, ClusterKind>& kind_of,
                const std::vector<Eigen::Vector3d>& X0, double t_transf, double t_static = 0.0);
  void add_frame(const std::vector<Eigen::Vector3d>& Xf);
  std::vector<KindChange> changes() const;

 private:
  struct Tally {
    double n = 0.0;
    double rigid = 0.0, stretch = 0.0;  // squared residuals summed over the frames
    bool rigid_off = false;             // the rigid fit's RMS residual above t_transf at a frame
    double moved = 0.0;                 // largest RMS displacement of the rigid fit from frame 0
    FitSums at_rest;                    // x: frame-0 positions (centred), y: 0
  };
  std::vector<int> labels_;
  CentredPoints frame0_;
  double t_transf_;
  double t_static_;
  int frames_ = 0;
  std::map<int, Tally> tally_;  // the rigid clusters
};

}  // namespace meshseq
