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
//   - the stretch explains the motion: its squared residual summed over the frames at which
//     the cluster has moved (its rigid fit moves it by more than t_static; every frame when
//     t_static is 0) is at most a quarter of the rigid fit's (the steps' model selection: half
//     the RMS). At a frame before it moves both fits lie on the noise alike, and summing them
//     would pull the ratio towards 1 (a part that stretches only over the last frames);
//   - the rigid model does not: its RMS residual exceeds t_transf at some frame.
// The stretch is not also asked to fit within t_transf at every frame: before the relaxation a
// cluster still holds a few vertices of its neighbour, which the stretch cannot follow late in
// the sequence (measured on noisy tubes). Static and stretched clusters are left as they are.
//
// On a registered sequence the tracked positions carry each vertex's own error: the tracking
// snaps a frame-0 vertex to the nearest vertex of every frame (paper eq. 1), about half an edge
// at each, independently from vertex to vertex. Both models' residuals share it, so it pulls
// their ratio towards 1 (the generated tubes' stretched part: 0.43-0.56 clean, 0.69-0.81 at
// noise 0.1 %, where its rigid parts read 0.90-0.98). With `adj`, the two models are fitted on
// positions averaged over each vertex's kSmoothRings rings within its cluster, in frame 0 and
// frame f alike: a linear motion (rigid, uniaxial stretch) maps the averages exactly as it maps
// the vertices, while the independent errors fall by the neighbourhood's size (about 19
// vertices, against min_cluster's 3 % of the mesh). Measured on the tubes' final clusters:
// stretched 0.08-0.17 clean and 0.25-0.42 noisy, rigid and still 0.58 and more
// (docs/method.md). The static test keeps the positions as they are.
//
// Construction  labels (final cluster of every frame-0 vertex), kind_of (cluster id -> kind),
//               X0 (frame-0 positions), t_transf and t_static (input units; t_static 0: no
//               cluster is found static), adj (frame 0's adjacency: the stretch test on
//               positions averaged within clusters, for a registered sequence; null: as they are),
//               still_only: the stillness test alone, of the stretched clusters as well as the
//               rigid ones (changes() gives only the clusters found static; after a split,
//               whose parent keeps its kind on the side that may be still).
// add_frame(Xf)  the positions at frame f (f = 1 .. N-1, any order) of the frame-0 vertices.
// changes()     the rigid clusters found static, with their ratio (largest RMS displacement of
//               the rigid fit from frame 0, over t_static; < 1), and those found stretched, with
//               theirs (stretch over rigid squared residual, summed over the frames), by id.
// Memory: a cluster's tallies and its frame-0 sums; per frame, one fit's sums a cluster.
#pragma once
#include <map>
#include <vector>

#include "meshseq/fit/centred_points.h"
#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_kind.h"

namespace meshseq {

struct KindChange {
  int cluster;
  ClusterKind to;  // the kind over the sequence
  double ratio;    // static: largest RMS displacement of the fit over t_static (< 1);
                   // stretched: stretch over rigid squared residual, over the frames (<= 1/4)
  // What the test read: "positions" (SequenceKinds), "averaged positions" (SequenceKinds with
  // the adjacency), "surfaces" (SurfaceKinds), "stretch merge" (SequenceStretchMerge's gain).
  const char* read = "positions";
};

class SequenceKinds {
 public:
  // Rings of the neighbourhood the stretch test averages positions over (see above).
  static constexpr int kSmoothRings = 2;

  SequenceKinds(std::vector<int> labels, const std::map<int, ClusterKind>& kind_of,
                const std::vector<Eigen::Vector3d>& X0, double t_transf, double t_static = 0.0,
                const Adjacency* adj = nullptr, bool still_only = false);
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
  // The mean over the neighbourhood of every vertex of the rigid clusters (itself first).
  Eigen::Vector3d averaged(const std::vector<Eigen::Vector3d>& X, std::size_t v) const;

  std::vector<int> labels_;
  CentredPoints frame0_;
  std::vector<std::vector<int>> around_;       // per vertex, its neighbourhood (empty: no averaging)
  std::vector<Eigen::Vector3d> frame0_averaged_;  // centred frame-0 positions, averaged
  double t_transf_;
  double t_static_;
  bool still_only_;
  int frames_ = 0;
  std::map<int, Tally> tally_;  // the rigid clusters (and the stretched ones, still_only)
};

}  // namespace meshseq
