// SequenceStatic: after the last step of a dynamic mesh, the regions of a static cluster that
// moved away from frame 0 over the sequence, though no single step moved them by T_static.
//
// A part that moves slowly (less than T_static a step: a long sequence of small noisy steps)
// passes the static test at every step and stays inside a static cluster, and the later stages
// leave static clusters alone. From frame 0 to frame f its motion has added up. For a dynamic
// mesh T_static is the level a still vertex's displacement between two frames passes once in
// all the vertex-steps of the sequence (ThresholdEstimator); a still vertex's displacement
// from frame 0 to frame f has the same law (the noise of two frames), so in expectation not
// one still vertex of the sequence passes it at any frame either. The vertices of a static
// cluster whose displacement from frame 0 passes T_static at some frame are therefore moving;
// each connected region of them (on the frame-0 mesh, inside the cluster) of at least
// min_size vertices becomes a moving piece, first moving at the step before the first frame
// at which most of its vertices had passed. A registered sequence's tracked positions drift
// from frame 0 (nearest-vertex tracking), and that law does not hold there: not used.
//
// The rigid clusters in `rigid` too (the caller gives a dynamic mesh's rigid roots, the
// clusters no motion cut from another, when T_transf = T_static: the tolerance of rigid
// clusters is the noise's). An object carried along as a whole has no static cluster: its
// still part is a rigid root, and a slow part inside it drifts away from the root's rigid
// motion instead of from frame 0. When that cluster is rigid up to the noise, a vertex's
// residual from its rigid fit, frame 0 to frame f, has the law of a still vertex's
// displacement, and the same test applies to it. The fit is trimmed (refitted 4 times on the
// half of the cluster it explains best), so that the slow part does not tilt it, and started
// from each quarter of the cluster along its long axis, the best kept half winning (a slow
// end can pass for a turn of the whole; a fit started from all of it may settle between the
// two). Clusters cut
// from another by a motion are not searched: on a skinned mesh they bend by more than the
// noise over the sequence (the noisy horse at 0.1 %: 6 pieces cut, 0.94 -> 0.70 frame-0 ARI
// against the clean horse's), and the split search is theirs.
//
// Construction  adj (frame-0 adjacency), labels (final cluster of every frame-0 vertex),
//               kind_of (cluster id -> kind), X0 (frame-0 positions), t_static (input units,
//               > 0), min_size (the smallest piece, min_cluster vertices), rigid (rigid
//               clusters searched too; others are ignored).
// add_frame(Xf)  the positions at frame f = 1 .. N-1, in order, of the frame-0 vertices.
// pieces()      the moving pieces found, largest first.
// Memory: two numbers a vertex, and a residual a vertex of the rigid clusters.
#pragma once
#include <map>
#include <set>
#include <vector>

#include <Eigen/Core>

#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_kind.h"

namespace meshseq {

struct MovingPiece {
  int parent;                // the static (or rigid) cluster it was part of
  int piece = -1;            // the id it takes (set by whoever applies it)
  std::vector<int> members;  // frame-0 vertices, ascending
  int first_frame;           // the step i whose frame i+1 it had moved away at (most of it)
};

class SequenceStatic {
 public:
  SequenceStatic(const Adjacency& adj, std::vector<int> labels, const std::map<int, ClusterKind>& kind_of,
                 const std::vector<Eigen::Vector3d>& X0, double t_static, std::size_t min_size,
                 const std::set<int>& rigid = {});
  void add_frame(const std::vector<Eigen::Vector3d>& Xf);
  std::vector<MovingPiece> pieces() const;

 private:
  Adjacency adj_;  // a copy, as SequenceMerge keeps
  std::vector<int> labels_;
  std::vector<char> still_;   // per vertex: in a static cluster (the rigid ones: rigid_)
  std::vector<int> passed_;   // per vertex: the first frame its displacement passed t_static, -1 none
  std::vector<Eigen::Vector3d> X0_;
  double t_static_;
  std::size_t min_size_;
  std::map<int, std::vector<int>> rigid_;  // the rigid clusters searched: their members
  std::map<int, std::vector<std::vector<int>>> starts_;  // per cluster: its quarters (member indices)
  std::vector<double> residual_, best_residual_, sorted_;  // buffers: one cluster's residuals
  int frame_ = 0;
};

}  // namespace meshseq
