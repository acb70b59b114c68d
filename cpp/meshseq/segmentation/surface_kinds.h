// SurfaceKinds: a registered sequence's moving clusters (rigid or stretched) tested once more
// for stillness and for a uniform stretch, read on the frames' own surfaces instead of on the
// tracked positions.
//
// The tracked positions of a registered sequence follow only part of a stretch (the matching
// flattens it: the generated tubes' stretched part reaches 1.15-1.25 of its length by the last
// frame, against 1.56) and carry the tracking's own error, so under noise the tests on them
// (SequenceKinds) leave a stretched part rigid. A frame's surface carries neither. For every
// rigid cluster, from its frame-0 vertices (every k-th, at most kMaxPoints) onto frame f's
// triangles, the rigid motion and the uniaxial stretch are fitted (fit_onto_surface; the rigid
// one from the rigid fit to the tracked positions at f, the stretch from the tracked stretch and
// from the rigid result, the better kept), so the tracking only gives the start. The cluster is
// stretched when, over the frames at which it has moved (the better fit 4 x closer than rest, as
// below: at the others both fits lie on the noise alike, and summing them would pull the ratio
// towards 1),
//   - the stretch explains the surfaces: its squared distance to them summed over the frames is
//     at most a quarter of the rigid fit's (the steps' model selection, as in SequenceKinds);
//   - it grows: s > 1 at the frame where s is furthest from 1, and at no frame is the stretch
//     that explains the surface (a quarter of the rigid fit's distance or less) a shrinking one
//     that moves the cluster by more than t_transf (as below).
//     A distance to a surface cannot tell a compression from a stretch that flattens the cluster
//     onto its tangent plane (s -> 0), which any smooth surface lies near: clusters that hold a
//     joint do that (the decimated horse and the camel: ratios down to 0.16 with s = 0-0.6), and
//     so does a cluster whose tracking jumps (the horse: a cluster shrinking at some frames and
//     growing 2.5 times at others);
//   - the stretch moves the cluster by more than t_transf there: the RMS over the sample of
//     (s - 1) |(x - c) . a|, what it adds to a rigid motion. This stands for the steps' "and not
//     by a rigid motion": the rigid fit's own distance to the surface stays under t_transf, as
//     a distance to a surface does not see a slide along it.
// Measured (docs/method.md): on the generated tubes the stretched part reads 0.10-0.14 and their
// rigid parts 0.58 and more; no cluster of the decimated horse, the camel or the gears passes.
// A stretched cluster (the steps' or a stretch merge's verdict on the tracked positions) becomes
// rigid when that ratio is over kRigidOnSurfaces, and stays stretched otherwise: rigid parts that
// the stretch merges had joined read 0.63 and 0.87 on the surfaces, every stretched part measured
// 0.03-0.31 (a slice of one up to 0.27), so a limit between the two, not the quarter, which
// would flip slices near it back and forth.
//
// Before that, the cluster is static when at no frame read does the better of the two fits bring
// its typical point 4 x closer (the median squared distance) to the surface than its frame-0
// vertices lie where they are: no motion ever earns its parameters (the same quarter; the better
// of the two, as a rigid fit of a stretching part may do no better than rest). The median, as a
// cluster's boundary still holds some of its neighbour's vertices (the relaxation comes later),
// and the fits take up part of their motion: on a noisy 40-frame tube the still part's cluster
// read a mean 4.4 x closer at its worst frame, from one sampled point 16 x the noise off (the
// median: 2.45). The matching's bias drags a still part's end along with its moving neighbour,
// and noise then lets a step cut it off as rigid; its tracked positions move by about 4 x
// t_transf, but on the surfaces it stays put. Measured with the mean: such ends read 1.9 and 2.7
// at their worst frame, every cluster that moves 14 or more (the decimated horses, the camel,
// the gears, the tubes' moving parts); with the median, on the 40-frame tubes 1 and 3, still
// clusters 1.75 and 2.45, moving ones 9.5 and more. A distance to a surface does
// not see a slide along it, so a part that only slides along itself (a smooth cylinder turning
// about its axis) reads static, as its matching cannot see that motion either.
//
// Construction  labels (final cluster of every frame-0 vertex), kind_of (cluster id -> kind),
//               X0 (frame-0 positions), t_transf (input units), frames (N - 1: the frames
//               after frame 0), still_only: the stillness test alone (changes() gives only the
//               clusters found static; a cluster is no longer fitted once seen moving, and its
//               stretch not fitted when its rigid fit already shows it moving).
// frames()      the frames f (of 1 .. N-1, ascending) to fit: at most kMaxFrames, spread evenly
//               and ending at N - 1; none when every cluster is static.
// add_frame(Xf, mesh)  Xf: the tracked positions at frame f of the frame-0 vertices (the fits'
//               start), mesh: frame f's own mesh; for each f of frames(), in order.
// changes()     the clusters found static (ratio: the largest over the frames of the median
//               squared distance at rest over the better fit's; at most 4), the rigid ones found
//               stretched and the stretched ones found rigid (ratio: stretch over rigid squared
//               distance, summed over the frames), by id.
// Memory: the samples' indices and a few numbers a cluster; one AABB tree at a time.
#pragma once
#include <map>
#include <vector>

#include <Eigen/Dense>

#include "meshseq/mesh.h"
#include "meshseq/segmentation/cluster_sample.h"
#include "meshseq/segmentation/cluster_kind.h"
#include "meshseq/segmentation/sequence_kinds.h"

namespace meshseq {

class SurfaceQueries;

class SurfaceKinds {
 public:
  // Points of a cluster fitted at each frame: the fits have at most 9 parameters, and every
  // k-th vertex in index order spreads over the cluster (ClusterSample). The tubes' stretched
  // part reads 0.10-0.14 with 100 points, 0.14-0.16 with every vertex (docs/method.md), at a
  // third of the time of 300 points.
  static constexpr std::size_t kMaxPoints = 100;
  // Frames fitted: at most this many, spread evenly over the sequence and ending at its last
  // frame (the ratio is a sum over frames; a sample of them estimates it, as the matching's
  // roughness is read on 12 pairs).
  static constexpr int kMaxFrames = 12;
  // Stretch over rigid squared distance to the surfaces over which a stretched cluster is rigid
  // (see above).
  static constexpr double kRigidOnSurfaces = 0.5;

  // The frames of 1 .. `frames` a test on the surfaces reads: at most kMaxFrames, spread evenly
  // and ending at `frames`.
  static std::vector<int> spread_frames(int frames);

  SurfaceKinds(const std::vector<int>& labels, const std::map<int, ClusterKind>& kind_of,
               const std::vector<Eigen::Vector3d>& X0, double t_transf, int frames, bool still_only = false);
  const std::vector<int>& frames() const { return frames_; }
  void add_frame(const std::vector<Eigen::Vector3d>& Xf, const TriangleMesh& mesh);
  std::vector<KindChange> changes() const;

 private:
  struct Tally {
    ClusterSample sample;               // the points fitted (kMaxPoints at most)
    ClusterKind was;                    // its kind before the test
    double rigid = 0.0, stretch = 0.0;  // mean squared distances, summed over the frames
    double s = 1.0;                     // the stretch furthest from 1 over the frames
    bool collapsed = false;             // at a frame the stretch explains, it shrinks (see above)
    double still = 0.0;                 // the largest over the frames of rest over rigid (see above)
    bool moves = false;                 // at a frame a fit is 4 x closer than rest
    double moved = 0.0;                 // there: RMS of (s - 1) |(x - c) . a| over the sample
  };
  // One cluster at one frame (the clusters of a frame are fitted in parallel).
  void add(Tally& t, const SurfaceQueries& surface, const std::vector<Eigen::Vector3d>& Xf) const;

  std::size_t vertices_;  // frame 0's vertex count
  double t_transf_;
  bool still_only_;
  std::vector<int> frames_;  // see frames()
  std::map<int, Tally> tally_;  // the rigid and stretched clusters
  int added_ = 0;               // frames read
};

}  // namespace meshseq
