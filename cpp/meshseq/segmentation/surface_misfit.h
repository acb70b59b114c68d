// SurfaceMisfit: the error that chooses a registered sequence's stride. For each candidate
// segmentation (one per stride), the share of frame 0's vertices that its clusters, moved by
// their kinds' models fitted onto a frame's own surface, leave further than t_transf from it.
//
// A dynamic mesh's stride is chosen on the residuals from frame 0 of each segmentation's
// clusters (sequence_errors). A registered sequence's tracked positions drift, and that drift
// fills such a residual alike for every stride (docs/method.md). A frame's own surface carries
// no drift (SurfaceKinds reads kinds there for the same reason). And a mean squared distance to
// the surface is dominated by the noise, common to every stride; the share of the vertices a
// cluster's model leaves further than t_transf, the residual a cluster tolerates, counts only
// what the segmentation fails to explain.
//
// For every cluster of every segmentation, from its frame-0 vertices (every k-th, at most
// kMaxPoints) onto frame f's triangles: static, the vertices where they are; rigid, the rigid motion
// fitted onto the surface (fit_onto_surface, from the rigid fit to the tracked positions);
// stretched, the uniaxial stretch (fit_stretch_onto_surface). Each sampled vertex stands for
// (cluster size / sample size) vertices.
//
// Construction  labels (per segmentation, the final cluster of every frame-0 vertex), kinds (per
//               segmentation, cluster id -> kind; a missing id reads rigid), X0 (frame-0
//               positions), t_transf (input units), frames (N - 1: the frames after frame 0).
// frames()      the frames f (of 1 .. N-1, ascending) to read: SurfaceKinds::spread_frames.
// add_frame(Xf, mesh)  Xf: the tracked positions at frame f of the frame-0 vertices (the fits'
//               start; the tracking is the same for every stride), mesh: frame f's own mesh;
//               for each f of frames(), in order.
// errors()      per segmentation, the share of vertex-frames left further than t_transf. A share
//               is read as at least one sampled vertex at one frame: a sample that shows no
//               misfit does not make a stride infinitely better than one that shows a few.
// Memory: the samples' indices and two numbers a cluster; one AABB tree at a time.
#pragma once
#include <map>
#include <vector>

#include <Eigen/Dense>

#include "meshseq/mesh.h"
#include "meshseq/segmentation/cluster_kind.h"
#include "meshseq/segmentation/cluster_sample.h"

namespace meshseq {

class SurfaceMisfit {
 public:
  // Points of a cluster read at each frame. The share is a count, and with SurfaceKinds' 100 its
  // sampling error is as large as the gaps it must read: the 40-frame noisy tube of seed 1 at
  // k = 4 read 0.012 or 0.018 by the sample drawn, against 0.031 at k = 2 (docs/method.md).
  static constexpr std::size_t kMaxPoints = 300;

  SurfaceMisfit(const std::vector<std::vector<int>>& labels, const std::vector<std::map<int, ClusterKind>>& kinds,
                const std::vector<Eigen::Vector3d>& X0, double t_transf, int frames);
  const std::vector<int>& frames() const { return frames_; }
  void add_frame(const std::vector<Eigen::Vector3d>& Xf, const TriangleMesh& mesh);
  std::vector<double> errors() const;

 private:
  struct Sample {
    ClusterKind kind = ClusterKind::rigid;
    ClusterSample points;  // the points read (kMaxPoints at most)
    double weight = 1.0;   // vertices a sampled one stands for
  };
  struct Tally {
    std::vector<Sample> clusters;
    double over = 0.0, total = 0.0;  // weighted vertex-frames further than t_transf, and all
    double floor = 0.0;              // the weight of one sampled vertex-frame
  };
  std::size_t vertices_;
  double t_transf_;
  std::vector<int> frames_;
  std::vector<Tally> tally_;  // per segmentation
};

}  // namespace meshseq
