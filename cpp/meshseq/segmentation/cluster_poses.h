// ClusterPoses: the motion of every cluster from frame 0 onto a frame's own surface, by its
// kind's model, and where those motions carry the frame-0 vertices.
//
// A registered sequence's tracked positions drift: nearest-vertex tracking random-walks across
// boundaries and follows only part of a stretch (docs/method.md, "Boundaries on the frames'
// surfaces"). A frame's own surface carries neither. The final boundaries (SurfaceRelaxation)
// and the labels of every frame (the remapping's `tracked`, remapping/remap.h) are therefore
// read from the clusters' motions fitted onto the surfaces, the tracking giving the fits'
// starts.
//
// A distance to a surface does not see where on the surface a point lands, so a fit can slide
// a cluster onto another part (a leg onto its neighbour: the decimated horse). A pose is kept
// only where it and the tracking agree on where the cluster is, up to its boundaries: at least
// kMinAgreement of its posed vertices land on vertices of the frame that the tracking's own
// remapping labels with it.
//
// Construction  labels (final cluster of every frame-0 vertex), kind_of (cluster id -> kind;
//               missing: rigid), X0 (frame-0 positions). Each cluster is fitted on every k-th
//               of its vertices, at most kMaxPoints (ClusterSample).
// at(mesh, Xf)  frame f: mesh its own mesh, Xf the tracked positions there of every frame-0
//               vertex (vertices of mesh). Returns, by cluster id, the motion (the identity for
//               a static cluster, fit_onto_surface (rigid) or fit_stretch_onto_surface
//               (stretched) started from the fits to Xf; a fit that blew up falls back to the fit
//               to Xf) and the agreement (the share above) and whether the pose is kept; and per
//               frame-0 vertex `track`, the vertex of frame f nearest to where its cluster's
//               kept pose carries it, or the tracked one. The clusters are fitted on all cores.
// Memory: the samples' indices. Thread-safe once built.
#pragma once
#include <map>
#include <vector>

#include <Eigen/Dense>

#include "meshseq/fit/motion.h"
#include "meshseq/matching/projection.h"
#include "meshseq/mesh.h"
#include "meshseq/segmentation/cluster_kind.h"
#include "meshseq/segmentation/cluster_sample.h"

namespace meshseq {

class ClusterPoses {
 public:
  // As SurfaceMisfit's. SurfaceKinds' 100 did worse on the longer and the turned sequences (a
  // noisy 40-frame tube 0.944 -> 0.804, noisy tubes turned 20 degrees a frame 0.936 / 0.931 ->
  // 0.898 / 0.915; the 10-frame tubes alike), for a fifth less time (docs/method.md).
  static constexpr std::size_t kMaxPoints = 300;
  // A pose is kept when it puts the majority of the cluster where the tracking puts it.
  static constexpr double kMinAgreement = 0.5;

  ClusterPoses(const std::vector<int>& labels, const std::map<int, ClusterKind>& kind_of,
               const std::vector<Eigen::Vector3d>& X0);

  struct Pose {
    Motion motion;
    double agreement = 0.0;
    bool kept = false;
  };
  struct Frame {
    std::map<int, Pose> pose;
    std::vector<int> track;
  };
  Frame at(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& Xf) const;
  // The same, with surface the caller's SurfaceQueries of mesh (one tree for its own queries too).
  Frame at(const TriangleMesh& mesh, const SurfaceQueries& surface, const std::vector<Eigen::Vector3d>& Xf) const;

 private:
  struct Cluster {
    int id;
    ClusterKind kind;
    ClusterSample sample;
  };
  std::vector<int> labels_;
  std::vector<Eigen::Vector3d> X0_;
  std::vector<Cluster> clusters_;
};

}  // namespace meshseq
