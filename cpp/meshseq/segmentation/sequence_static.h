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
// Construction  adj (frame-0 adjacency), labels (final cluster of every frame-0 vertex),
//               kind_of (cluster id -> kind), X0 (frame-0 positions), t_static (input units,
//               > 0), min_size (the smallest piece, min_cluster vertices).
// add_frame(Xf)  the positions at frame f = 1 .. N-1, in order, of the frame-0 vertices.
// pieces()      the moving pieces found, largest first.
// Memory: two numbers a vertex.
#pragma once
#include <map>
#include <vector>

#include <Eigen/Core>

#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_kind.h"

namespace meshseq {

struct MovingPiece {
  int parent;                // the static cluster it was part of
  int piece = -1;            // the id it takes (set by whoever applies it)
  std::vector<int> members;  // frame-0 vertices, ascending
  int first_frame;           // the step i whose frame i+1 it had moved away at (most of it)
};

class SequenceStatic {
 public:
  SequenceStatic(const Adjacency& adj, std::vector<int> labels, const std::map<int, ClusterKind>& kind_of,
                 const std::vector<Eigen::Vector3d>& X0, double t_static, std::size_t min_size);
  void add_frame(const std::vector<Eigen::Vector3d>& Xf);
  std::vector<MovingPiece> pieces() const;

 private:
  Adjacency adj_;  // a copy, as SequenceMerge keeps
  std::vector<int> labels_;
  std::vector<char> still_;   // per vertex: in a static cluster
  std::vector<int> passed_;   // per vertex: the first frame its displacement passed t_static, -1 none
  std::vector<Eigen::Vector3d> X0_;
  double t_static_;
  std::size_t min_size_;
  int frame_ = 0;
};

}  // namespace meshseq
