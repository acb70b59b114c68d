// SequenceStretchMerge: after the last step, adjacent clusters that one uniform stretch over
// the whole sequence explains as well as their own motions are merged into a stretched cluster.
//
// A slow stretch moves a part by little more than the matching error in one step, so the steps
// cut it into slices that each pass as rigid (docs/method.md): every slice is short, and its
// own stretch is within the tolerance. Summed over the steps, and from frame 0 to every later
// frame where the stretch adds up, one stretch of the slices together fits them as well as
// their separate motions do, while two parts that turn or move apart cannot be fitted by one
// stretch. So for adjacent clusters A and B, neither static, with the squared residuals of
// their fits (each cluster's own model: rigid or stretch) summed over the steps (the motion
// X -> X + D of every step) and, apart, over the frames (frame 0 -> frame f),
//
//     fit(A, B)  = stretch(A u B) / (own(A) + own(B))   <= kStretchMergeFit
//     gain(A, B) = stretch(A u B) / rigid(A u B)         <= kStretchMergeGain
//
//     apart(A, B) = stretch(A u B) / (best(A) + best(B))     <= kStretchMergeApart
//
// in both sums. fit: the one stretch does as well as the two motions (9 parameters against
// 12). gain: the union is stretched, not rigid (two slices of one rigid part pass the fit
// test too; the merges of SequenceMerge are theirs). apart: nor does a stretch of each alone
// do much better (best: the cluster's own motion or a stretch of its own, whichever fits it
// better); a part that stays still while the whole object moves is rigid, not static, and
// with the stretching part beside it passes the first two tests (it is fixed, its neighbour
// moves away along the axis: a coarse stretch of the two). Both sums, because each alone is fooled:
// over one step the small rotation at a bending joint is partly a stretch along an oblique
// axis (a shear is a rotation and a stretch), and from frame 0 on, a registered sequence's
// tracking drifts and bunches vertices up, which a stretch of s < 1 fits (measured on the
// decimated horse: docs/method.md). Pairs are merged best first (the larger of their two
// fits), recomputed after each merge; the cluster born at the earlier step (the larger at a
// tie) keeps its id and becomes stretched.
//
// Construction  adj (frame-0 adjacency), labels (final cluster of every frame-0 vertex),
//               kind_of and first_of (cluster id -> kind, first step), X0 (frame-0 positions).
// add_frame(Xf)  the positions at frame f (f = 1 .. N-1, any order) of the frame-0 vertices;
//               keeps every cluster's fit sums of the frame (no positions).
// add_step(X, D)  one step (any order): X + D at frame i+1 of the vertices at X at frame i;
//               keeps every cluster's fit sums of the step.
// merge()       merges as above; returns the merges made (ratio: fit), in order.
// labels()      after them; kinds(): the clusters made stretched here (not already stretched),
//               with their gain (ratio).
// Memory: per frame and cluster one FitSums.
#pragma once
#include <map>
#include <vector>

#include "meshseq/fit/fit_sums.h"
#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_kind.h"
#include "meshseq/segmentation/sequence_kinds.h"
#include "meshseq/segmentation/sequence_merge.h"

namespace meshseq {

// Measured on generated unconstrained tubes with the patch-refined matching (docs/method.md),
// over the frames / the steps: slices of one stretched part fit 0.79-1.02 / 0.89-0.96 and
// gain 0.62-0.72 / 0.57-0.65 (with every pair also started from the motion before, over the
// frames up to 0.85: 0.816-0.845 on the five noisy tubes left in two slices); a slice and its
// neighbouring part fit 1.26 / 4.4 and more; two slices of one rigid part gain 0.98-0.99. The
// gain limit sits between 0.85 and 0.98.
inline constexpr double kStretchMergeFit = 1.1;
inline constexpr double kStretchMergeGain = 0.9;
// apart(A, B) = stretch(A u B) / (best(A) + best(B)), best: the cluster's own motion or a stretch
// of its own, whichever fits it better. Measured on generated unconstrained tubes (24 noisy,
// 12 clean, 16 moved or turned as a whole), over the steps, among the pairs the two tests
// above pass: slices of one stretched part 1.03-1.32; a still part (made rigid by a motion of
// the whole object, or a static cluster taken as rigid) and the stretched part beside it
// 1.78-2.09, the stretched part being much better fitted by a stretch of its own. Over the
// frames the two overlap (1.03-1.16 against 1.27-1.52); the limit sits between 1.32 and 1.78.
inline constexpr double kStretchMergeApart = 1.5;

class SequenceStretchMerge {
 public:
  SequenceStretchMerge(const Adjacency& adj, std::vector<int> labels, std::map<int, ClusterKind> kind_of,
                       std::map<int, int> first_of, const std::vector<Eigen::Vector3d>& X0);
  void add_frame(const std::vector<Eigen::Vector3d>& Xf);
  void add_step(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D);
  std::vector<Merge> merge();
  const std::vector<int>& labels() const { return labels_; }
  const std::vector<KindChange>& kinds() const { return kinds_; }

 private:
  struct Cluster {
    ClusterKind kind;
    int first;
    double n = 0.0;
    std::vector<FitSums> frames;  // per frame: x frame-0 position, y position at the frame (centred)
    std::vector<FitSums> steps;   // per step: x position at frame i, y at frame i+1 (centred)
  };
  // fit and gain of the union of a and b over one of the two sums (frames or steps).
  static bool passes(const std::vector<FitSums>& a, ClusterKind ka, const std::vector<FitSums>& b, ClusterKind kb,
                     double& fit, double& gain);
  Adjacency adj_;  // a copy, as SequenceMerge keeps
  std::vector<int> labels_;
  std::vector<Eigen::Vector3d> X0_;  // relative to the frame-0 centroid
  Eigen::Vector3d centre0_;
  std::map<int, Cluster> clusters_;
  std::map<int, double> made_;  // clusters made stretched here (not stretched before), their gain
  std::vector<KindChange> kinds_;
};

}  // namespace meshseq
