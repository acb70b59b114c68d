// SequenceMerge: after the last step of a registered sequence, adjacent clusters whose motions
// over the whole sequence differ by no more than the registration error could make are merged.
//
// A registration's error is smooth in space, so for one step a region of it looks like a part
// moving on its own, and the steps cut it off (a static vertex's error is as large as a slowly
// stretched vertex's motion: docs/matching.md). Errors of different steps are independent,
// while a part's own motion goes on: composed over the steps, the motions of two sides of a
// real joint drift apart about linearly, those of the two sides of a cut the error made only as
// a random walk. So for adjacent clusters A and B, with T_c,k the composition of cluster c's
// fitted per-step motions (its kind's model) from frame 0 to frame k+1,
//
//     ratio(A, B) = max over k of  RMS over the vertices v of A and B of |T_A,k(x_v) - T_B,k(x_v)|
//                                  / (error x sqrt(2 (k + 1)))
//
// where x_v is the frame-0 position and `error` the RMS error of one step's displacement: each
// of the two fits takes up at most the error of its own vertices, so one step's difference is
// at most sqrt(2) x error RMS, and k + 1 independent steps add up to sqrt(k + 1) times that.
// Pairs with ratio below `limit` are merged, lowest first, recomputed after each merge; the
// cluster born at the earlier step (the larger at a tie) keeps its id and kind.
//
// windows (a dynamic mesh): the ratio is also taken over every window of steps s .. k, the two
// motions composed from frame s to frame k + 1 and compared on the two clusters' positions at
// frame s, over error x sqrt(2 (k - s + 1)). Counted from frame 0, a part that moves only over
// the last steps is diluted by the steps before, when neither cluster moved: a stretch over the
// last step of 8 reads 0.63 from frame 0 and 1.68 over its own step (random tubes at noise
// 0.1 %, docs/method.md). On a dynamic mesh the error is the frames' noise, which a cluster's
// fit averages out, so a window of one step is held by the same bound. On a registered
// sequence a step's error varies from step to step about the mean that `error` estimates, and
// the largest over all windows finds the worst steps: the 40-frame tubes gain clusters cut by
// the error (5 of 6), so the ratio stays counted from frame 0 there.
//
// Construction  adj (frame-0 adjacency), labels (final cluster of every frame-0 vertex),
//               kind_of and first_of (cluster id -> kind, first step), X0 (frame-0
//               positions), error (input units, > 0), limit, windows (above).
// add_step(X, D)  one step, in order: X[a] the position at frame i of frame-0 vertex a, X + D
//               at frame i+1; keeps every cluster's fit sums of the step (no positions).
// merge()       merges as above; returns the merges made, in order; labels() after them.
// Memory: per step and cluster one FitSums.
#pragma once
#include <map>
#include <set>
#include <vector>

#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_kind.h"

namespace meshseq {

struct Merge {
  int cluster;   // the cluster merged away
  int into;      // the cluster that took its vertices
  double ratio;  // its ratio, as above (< limit)
  const char* read = "tracked";  // stretch merges: on the tracked positions, or "surfaces"
};

class SequenceMerge {
 public:
  SequenceMerge(const Adjacency& adj, std::vector<int> labels, std::map<int, ClusterKind> kind_of,
                std::map<int, int> first_of, const std::vector<Eigen::Vector3d>& X0, double error, double limit,
                bool windows = false);
  void add_step(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D);
  // Clusters seen moving on the frames' own surfaces (a registered sequence): never merged into
  // a still cluster, whatever their tracked motions say. Before merge().
  void keep_moving(std::set<int> moving) { moving_ = std::move(moving); }
  std::vector<Merge> merge();
  const std::vector<int>& labels() const { return labels_; }

 private:
  struct Cluster {
    ClusterKind kind;
    int first;
    FitSums frame0;                 // x: frame-0 position minus centre0_, y: 0
    std::vector<FitSums> steps;     // per step, relative to that step's centre
    std::vector<Affine> composed;   // frame 0 -> frame k+1, input coordinates
    std::vector<Motion> motions;    // step k's fitted motion, input coordinates
  };
  void compose(Cluster& c) const;
  double ratio(const Cluster& a, const Cluster& b) const;
  double window_ratio(const Cluster& a, const Cluster& b) const;
  bool apart_from_still(int a, int b) const;

  Adjacency adj_;  // a copy, as SequenceRelaxation keeps
  std::vector<int> labels_;
  Eigen::Vector3d centre0_;
  std::vector<Eigen::Vector3d> step_centres_;
  std::map<int, Cluster> clusters_;
  double error_;
  double limit_;
  bool windows_;
  std::set<int> moving_;
};

}  // namespace meshseq
