// SurfaceRelaxation and ClusterPoses on a bumpy tube along x (length 3) in two parts: x < 1.5
// still, x >= 1.5 turning about the y axis through (1.5, 0, 0), 8 degrees more at every frame.
// Every frame is the frame-0 mesh with its vertices moved, so its surface is exactly known and
// vertex v of every frame is frame-0 vertex v. The "tracked" positions, the fits' start, are off
// as a matching's are: the turning part's first rings left with the still part's motion.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "meshseq/matching/projection.h"
#include "meshseq/segmentation/cluster_poses.h"
#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/surface_relaxation.h"
#include "meshes.h"

using namespace meshseq;

namespace {

constexpr int kAlong = 60, kAround = 24;  // bumpy_tube's (meshes.h): rings 0.05 apart

int part_of(const Eigen::Vector3d& p) { return p.x() < 1.49 ? 0 : 1; }

Eigen::Vector3d turned(const Eigen::Vector3d& p, double degrees) {
  if (part_of(p) == 0) return p;
  const Eigen::Vector3d joint(1.5, 0.0, 0.0);
  return joint + Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d::UnitY()) * (p - joint);
}

struct Sequence {
  TriangleMesh m0;
  std::vector<TriangleMesh> frames;               // frames 1 .. 4
  std::vector<std::vector<Eigen::Vector3d>> tracked;  // the fits' starts, per frame
  std::vector<int> truth;
};

// The tracked positions leave the turning part's first `lag` rings with the still part.
Sequence sequence(int lag) {
  Sequence s;
  s.m0 = test::bumpy_tube(kAlong, kAround);
  for (const auto& v : s.m0.V) s.truth.push_back(part_of(v));
  for (int f = 1; f <= 4; ++f) {
    TriangleMesh m = s.m0;
    std::vector<Eigen::Vector3d> X;
    for (auto& v : m.V) {
      X.push_back(v.x() < 1.49 + 0.05 * lag ? v : turned(v, 8.0 * f));
      v = turned(v, 8.0 * f);
    }
    s.frames.push_back(std::move(m));
    s.tracked.push_back(std::move(X));
  }
  return s;
}

// Labels whose boundary lies `rings` rings into the turning part.
std::vector<int> shifted_labels(const TriangleMesh& m, int rings) {
  std::vector<int> l;
  for (const auto& v : m.V) l.push_back(v.x() < 1.49 + 0.05 * rings ? 0 : 1);
  return l;
}

std::size_t wrong(const std::vector<int>& labels, const std::vector<int>& truth) {
  std::size_t n = 0;
  for (std::size_t v = 0; v < labels.size(); ++v) n += labels[v] != truth[v];
  return n;
}

const std::map<int, ClusterKind> kKinds = {{0, ClusterKind::static_}, {1, ClusterKind::rigid}};

}  // namespace

TEST_CASE("On the surfaces, a boundary two rings into the turning part moves back to the joint", "[surface]") {
  const Sequence s = sequence(2);
  const std::vector<int> start = shifted_labels(s.m0, 2);
  REQUIRE(wrong(start, s.truth) == 2 * kAround);
  const Adjacency adj(s.m0);
  SurfaceRelaxation r(adj, start, kKinds, s.m0.V, 3, 50);
  for (std::size_t f = 0; f < s.frames.size(); ++f) r.add_frame(s.tracked[f], s.frames[f]);
  const std::size_t moved = r.end();
  CHECK(moved >= static_cast<std::size_t>(kAround));
  // Within the ring the joint's triangles shear: at most one ring's worth of vertices left.
  CHECK(wrong(r.labels(), s.truth) <= static_cast<std::size_t>(kAround / 2));
}

TEST_CASE("On the surfaces, a boundary at the joint stays, and a cluster under min_size keeps its vertices", "[surface]") {
  const Sequence s = sequence(0);
  const Adjacency adj(s.m0);
  SurfaceRelaxation r(adj, s.truth, kKinds, s.m0.V, 3, 50);
  for (std::size_t f = 0; f < s.frames.size(); ++f) r.add_frame(s.tracked[f], s.frames[f]);
  r.end();
  CHECK(wrong(r.labels(), s.truth) <= static_cast<std::size_t>(kAround / 2));

  // The still part given as a sliver of it (its first two rings) and the rest as the turning
  // cluster: the turning cluster's motion does not explain the rest of the still part, but the
  // sliver may not give its vertices away below min_size (here 100 vertices: all it has).
  std::vector<int> sliver(s.m0.V.size(), 1);
  for (std::size_t v = 0; v < 2 * kAround; ++v) sliver[v] = 0;
  SurfaceRelaxation small(adj, sliver, kKinds, s.m0.V, 3, 100);
  for (std::size_t f = 0; f < s.frames.size(); ++f) small.add_frame(s.tracked[f], s.frames[f]);
  small.end();
  for (std::size_t v = 0; v < 2 * kAround; ++v) CHECK(small.labels()[v] == 0);
}

TEST_CASE("On the surfaces, a rigid slice across the joint under min_size is given to its two sides", "[surface]") {
  // Eight rings about the joint (x from 1.3 to 1.7, four on each side) as a rigid cluster of
  // their own: its fit is a compromise between still and turning, which each side's own
  // cluster beats. Its two middle rings lie more than 3 rings from either boundary.
  const Sequence s = sequence(0);
  const Adjacency adj(s.m0);
  std::vector<int> labels = s.truth;
  std::size_t slice = 0;
  for (std::size_t v = 0; v < labels.size(); ++v)
    if (s.m0.V[v].x() > 1.29 && s.m0.V[v].x() < 1.69) labels[v] = 2, ++slice;
  REQUIRE(slice == 8 * kAround);
  std::map<int, ClusterKind> kinds = kKinds;
  kinds[2] = ClusterKind::rigid;
  SurfaceRelaxation r(adj, labels, kinds, s.m0.V, 3, slice + 1);
  for (std::size_t f = 0; f < s.frames.size(); ++f) r.add_frame(s.tracked[f], s.frames[f]);
  r.end();
  REQUIRE(r.dissolved().size() == 1);
  CHECK(r.dissolved()[0].cluster == 2);
  CHECK(r.dissolved()[0].ratio < 1.0);
  CHECK(std::count(r.labels().begin(), r.labels().end(), 2) == 0);
  // Each side of the slice went to the cluster of its side (the joint's ring shears).
  CHECK(wrong(r.labels(), s.truth) <= static_cast<std::size_t>(kAround / 2));

  // With a min_size that its two middle rings meet, nothing takes it below min_size: the costs
  // alone move most of its outer rings, and the middle ones (no other cluster within 3 rings)
  // stay.
  SurfaceRelaxation small_rule(adj, labels, kinds, s.m0.V, 3, 2 * kAround);
  for (std::size_t f = 0; f < s.frames.size(); ++f) small_rule.add_frame(s.tracked[f], s.frames[f]);
  small_rule.end();
  CHECK(small_rule.dissolved().empty());
  const auto left = std::count(small_rule.labels().begin(), small_rule.labels().end(), 2);
  CHECK(left >= 2 * kAround);
  CHECK(left < 3 * kAround);
}

TEST_CASE("ClusterPoses carries each vertex by its cluster's motion onto the frame's surface", "[surface]") {
  const Sequence s = sequence(3);
  const ClusterPoses poses(s.truth, kKinds, s.m0.V);
  for (std::size_t f = 0; f < s.frames.size(); ++f) {
    const ClusterPoses::Frame frame = poses.at(s.frames[f], s.tracked[f]);
    REQUIRE(frame.track.size() == s.m0.V.size());
    // Both poses put the clusters where the tracking does, up to the three rings it lags.
    for (const auto& [id, pose] : frame.pose) {
      CHECK(pose.kept);
      CHECK(pose.agreement > 0.9);
    }
    std::size_t home = 0, nearest_tracked = 0;
    const std::vector<int> by_tracking = nearest_vertices(s.frames[f].V, s.tracked[f]);
    for (std::size_t v = 0; v < frame.track.size(); ++v) {
      home += frame.track[v] == static_cast<int>(v);
      nearest_tracked += by_tracking[v] == static_cast<int>(v);
    }
    // The tracked positions leave three rings behind; the posed ones land every vertex home.
    CHECK(nearest_tracked < frame.track.size() - 3 * kAround / 2);
    CHECK(home == frame.track.size());
  }
}
