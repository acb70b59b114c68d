// SurfaceRelaxation: a registered sequence's final boundaries moved to where the frames' own
// surfaces put them.
//
// The relaxation on the steps (SequenceRelaxation::add_pair) judges a vertex by the matched
// displacements, which blur across a joint (the patches leave part of the motion of one side on
// the first rings of the other; docs/matching.md) and flatten a stretch, so each boundary ends a
// ring or two off. Here every cluster's motion from frame 0 onto every frame's own surface
// (ClusterPoses) places the vertices near a boundary: a vertex that a cluster's motion carries
// onto the surface at every frame moves with that cluster. What a vertex is judged by:
//   - its cost under cluster c: the squared distance from c's motion of its frame-0 position
//     to frame f's surface, summed over the frames read;
//   - summed over its 2-ring (every vertex within two edges, each once), the neighbourhood on
//     which the thresholds are derived (ThresholdEstimator, the paper's E_T): a distance to a
//     surface does not see a slide along it, and a single vertex's cost carries frame 0's noise
//     and where it lies between the next frame's vertices;
//   - a vertex within `band` rings of a boundary takes the cluster within `band` rings of it of
//     lowest such cost (its own on a tie).
// A frame at which a cluster's pose is not kept (ClusterPoses: it and the tracking disagree on
// where the cluster is) is left out of the costs of the vertices near that cluster.
// Then, as SequenceRelaxation does: pieces cut off from their cluster rejoin the neighbour they
// share most edges with, and a cluster gives no vertex away when that would leave it under
// min_size (its vertices stay). Unless it is a slice across a joint, not a part: summed over its
// scored vertices, the cost under the best other cluster near each is below the cost under its
// own. Then it gives all its vertices away, each to that best other cluster, and those farther
// than `band` rings from its boundaries to the cluster most of their neighbours hold (ring by
// ring inwards).
//
// Construction  adj (frame-0 adjacency, which must outlive the relaxation), labels (final cluster of every frame-0 vertex),
//               kind_of (cluster id -> kind), X0 (frame-0 positions), band (rings around the
//               boundaries that may move), min_size (the min_cluster rule, in vertices).
// add_frame(Xf, mesh)  Xf: the tracked positions at frame f of the frame-0 vertices (the fits'
//               start), mesh: frame f's own mesh; for any frames after frame 0.
// end()         reassigns; returns the number of vertices that changed cluster.
// labels()      the labels, as reassigned by end().
// dissolved()   the slices end() gave away, each as {cluster, into (the cluster that took most
//               of it), ratio (the summed costs under the others over those under its own, < 1)}.
// Memory: per vertex within band + 2 rings of a boundary, a cost per cluster near it.
#pragma once
#include <map>
#include <vector>

#include <Eigen/Dense>

#include "meshseq/mesh.h"
#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_kind.h"
#include "meshseq/segmentation/cluster_poses.h"
#include "meshseq/segmentation/sequence_merge.h"

namespace meshseq {

class SurfaceRelaxation {
 public:
  static constexpr int kSmoothRings = 2;  // see above

  SurfaceRelaxation(const Adjacency& adj, const std::vector<int>& labels, const std::map<int, ClusterKind>& kind_of,
                    const std::vector<Eigen::Vector3d>& X0, int band = 3, std::size_t min_size = 0);
  void add_frame(const std::vector<Eigen::Vector3d>& Xf, const TriangleMesh& mesh);
  std::size_t end();
  const std::vector<int>& labels() const { return labels_; }
  const std::vector<Merge>& dissolved() const { return dissolved_; }

 private:
  const Adjacency& adj_;
  std::vector<int> labels_;
  std::vector<Eigen::Vector3d> X0_;
  ClusterPoses poses_;
  int band_;
  std::size_t min_size_;
  // The vertices scored (within band + kSmoothRings rings of a boundary), each with the
  // clusters within that many rings and its cost under each.
  std::vector<int> scored_;
  std::vector<std::vector<std::pair<int, double>>> costs_;
  std::vector<int> slot_;  // vertex -> index in scored_ (-1: not scored)
  std::vector<Merge> dissolved_;  // end(): the clusters given away whole, each as a merge
};

}  // namespace meshseq
