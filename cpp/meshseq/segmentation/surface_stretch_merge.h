// SurfaceStretchMerge: a registered sequence's stretched cluster and a rigid neighbour that one
// uniform stretch brings onto the frames' own surfaces as close as their own two motions do are
// merged into the stretched cluster.
//
// SequenceStretchMerge joins the slices of a slow stretch on the tracked positions, which follow
// only part of a stretch (SurfaceKinds). Where the stretched part meets a still one, the slice
// next to the joint barely moves, and under noise its own tests on the tracked positions sit at
// the limits: on two noisy 40-frame generated tubes a slice of 200-250 vertices (a quarter of the
// stretched part, with a few rings of the still part) stayed rigid beside the stretched cluster,
// which the surfaces had found stretched (the union's gain over the tracked frames 0.94, its
// fit over the steps 1.12, against limits of 0.9 and 1.1). The surfaces carry neither the
// flattening nor the tracking's error: for every pair of adjacent clusters A (stretched) and B
// (rigid), at each frame read (SurfaceKinds::spread_frames), A's points are fitted onto the
// frame's surface by a stretch, B's by a rigid motion, and the points of both by one stretch
// (ClusterSample::fit_onto: started from the tracked positions). With the mean squared distances
// summed over the frames, A's and B's weighted by their sizes,
//
//     fit(A, B) = union / (|A| own(A) + |B| own(B)) / (|A| + |B|)  <=  kStretchMergeFit
//
// (SequenceStretchMerge's limit: one stretch does as well as the two motions). A part that turns
// or moves off the stretch's axis (the next part of a chain) cannot be brought onto the surfaces
// by the stretch of its neighbour. Pairs are merged best first, each cluster once per pass (a
// union is a new cluster, whose fits are not known); the stretched cluster keeps its id.
//
// Construction  adj (frame-0 adjacency), labels (final cluster of every frame-0 vertex),
//               kind_of (cluster id -> kind), X0 (frame-0 positions), frames (N - 1).
// frames()      the frames to read (SurfaceKinds::spread_frames); none when no pair.
// add_frame(Xf, mesh)  Xf: the tracked positions at frame f of the frame-0 vertices, mesh:
//               frame f's own mesh; for each f of frames(), in order.
// merge()       the merges (ratio: fit), best first; labels() after them.
// Memory: a sample of at most SurfaceKinds::kMaxPoints points a cluster of a pair (each fitted
// once a frame, however many pairs it is in) and one a pair, and two sums a pair.
#pragma once
#include <map>
#include <vector>

#include <Eigen/Dense>

#include "meshseq/mesh.h"
#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_kind.h"
#include "meshseq/segmentation/cluster_sample.h"
#include "meshseq/segmentation/sequence_merge.h"

namespace meshseq {

class SurfaceStretchMerge {
 public:
  SurfaceStretchMerge(const Adjacency& adj, std::vector<int> labels, const std::map<int, ClusterKind>& kind_of,
                      const std::vector<Eigen::Vector3d>& X0, int frames);
  const std::vector<int>& frames() const { return frames_; }
  void add_frame(const std::vector<Eigen::Vector3d>& Xf, const TriangleMesh& mesh);
  std::vector<Merge> merge();
  const std::vector<int>& labels() const { return labels_; }

 private:
  struct Own {  // a cluster of some pair, fitted by its own model at each frame
    ClusterKind kind;
    double n;  // vertices
    ClusterSample sample;
    double mse = 0.0;  // at the frame last read
  };
  struct Pair {
    int stretched, rigid;
    ClusterSample both;
    double own = 0.0, joint = 0.0;  // summed over the frames: size-weighted own fits, the union's
  };
  std::vector<int> labels_;
  std::map<int, Own> own_;
  std::vector<Pair> pairs_;
  std::vector<int> frames_;
  int added_ = 0;
};

}  // namespace meshseq
