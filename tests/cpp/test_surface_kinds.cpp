// fit_onto_surface, SurfaceKinds and SurfaceMisfit on a bumpy tube along x (length 3) in three
// parts: x < 1 still, 1 <= x <= 2 stretching along x about x = 1, x > 2 carried along. Every
// frame is the frame-0 mesh with its vertices moved, so its surface is exactly known. The
// "tracked" positions given as the fits' start follow only half of the stretch, as a matching
// that flattens it does (docs/method.md, "Kinds over the whole sequence").
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "meshseq/fit/horn.h"
#include "meshseq/fit/stretch_fit.h"
#include "meshseq/fit/surface_fit.h"
#include "meshseq/matching/projection.h"
#include "meshseq/segmentation/surface_kinds.h"
#include "meshseq/segmentation/surface_misfit.h"
#include "meshes.h"

using namespace meshseq;
using meshseq::test::bumpy_tube;

namespace {

// x stretched by s between 1 and 2 (about x = 1); beyond 2 carried along.
Eigen::Vector3d stretched(const Eigen::Vector3d& p, double s) {
  Eigen::Vector3d q = p;
  if (p.x() > 2.0) q.x() += (s - 1.0);
  else if (p.x() > 1.0) q.x() = 1.0 + s * (p.x() - 1.0);
  return q;
}

int part_of(const Eigen::Vector3d& p) { return p.x() < 1.0 ? 0 : (p.x() <= 2.0 ? 1 : 2); }

FitSums sums(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& Y) {
  FitSums S;
  for (std::size_t k = 0; k < X.size(); ++k) S.add(X[k], Y[k]);
  return S;
}

}  // namespace

TEST_CASE("Fitted onto the next surface, a stretch the start followed by half is found whole", "[surface]") {
  const TriangleMesh m0 = bumpy_tube();
  TriangleMesh m1 = m0;
  for (auto& v : m1.V) v = stretched(v, 1.3);
  std::vector<Eigen::Vector3d> X, half;
  for (const auto& v : m0.V)
    if (part_of(v) == 1) {
      X.push_back(v);
      half.push_back(stretched(v, 1.15));
    }
  const SurfaceQueries surface(m1);
  const SurfaceFit stretch = fit_onto_surface(X, fit_stretch(sums(X, half)), surface, MotionKind::stretch);
  const SurfaceFit rigid = fit_onto_surface(X, fit_rigid(sums(X, half)), surface, MotionKind::rigid);
  CHECK(stretch.motion.kind == MotionKind::stretch);
  CHECK(stretch.motion.s == Approx(1.3).margin(0.01));
  CHECK(std::abs(stretch.motion.a.x()) == Approx(1.0).margin(1e-3));
  CHECK(std::sqrt(stretch.mse) < 1e-3);      // on the surface, tube units (length 3)
  CHECK(stretch.mse < 0.05 * rigid.mse);     // a rigid motion cannot follow it
  CHECK(rigid.motion.kind == MotionKind::rigid);
  CHECK((rigid.motion.L - rigid.motion.R).norm() == Approx(0.0).margin(1e-12));
}

TEST_CASE("A rigid motion is recovered onto the surface, and the stretch fit keeps s near 1", "[surface]") {
  const TriangleMesh m0 = bumpy_tube();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.1, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.02, -0.01, 0.03);
  TriangleMesh m1 = m0;
  for (auto& v : m1.V) v = R * v + t;
  std::vector<Eigen::Vector3d> X, start;
  for (const auto& v : m0.V)
    if (part_of(v) == 2) {
      X.push_back(v);
      start.push_back(v + Eigen::Vector3d(0.01, 0.0, 0.0));  // a start off by a slide
    }
  const SurfaceQueries surface(m1);
  const SurfaceFit rigid = fit_onto_surface(X, fit_rigid(sums(X, start)), surface, MotionKind::rigid);
  CHECK((rigid.motion.R - R).norm() < 1e-3);
  CHECK((rigid.motion.b - t).norm() < 1e-3);
  CHECK(std::sqrt(rigid.mse) < 1e-4);
  Motion from_rigid = rigid.motion;
  from_rigid.kind = MotionKind::stretch;
  const SurfaceFit stretch = fit_onto_surface(X, from_rigid, surface, MotionKind::stretch);
  CHECK(stretch.motion.s == Approx(1.0).margin(1e-2));
  CHECK(stretch.mse <= rigid.mse * (1.0 + 1e-9));
}

namespace {
// SurfaceKinds over `frames` frames of the tube whose middle part grows by `rate` a frame
// (shrinks for rate < 0), the tube cut into clusters by `labels` of kinds `kinds`.
std::vector<KindChange> surface_kinds(double rate, const std::vector<int>& labels,
                                      const std::map<int, ClusterKind>& kinds, int frames = 6, double roughness = 0.0,
                                      bool still_only = false, int from = 0) {
  const TriangleMesh m0 = bumpy_tube();
  SurfaceKinds k(labels, kinds, m0.V, 0.01, frames, still_only);
  REQUIRE(static_cast<int>(k.frames().size()) == frames);  // under kMaxFrames: every frame
  for (int f : k.frames()) {
    const double s = 1.0 + rate * std::max(0, f - from);  // from frame `from` on
    TriangleMesh mf = m0;
    std::vector<Eigen::Vector3d> tracked(m0.V.size());
    for (std::size_t v = 0; v < m0.V.size(); ++v) {
      mf.V[v] = stretched(m0.V[v], s);
      // A frame's own roughness (a capture's noise): off the surface by up to `roughness`,
      // radially, differently at every vertex and frame.
      const Eigen::Vector3d radial(0.0, mf.V[v].y(), mf.V[v].z());
      mf.V[v] += roughness * std::sin(12.9898 * static_cast<double>(v) + 78.233 * f) * radial.normalized();
      tracked[v] = stretched(m0.V[v], 1.0 + 0.5 * (s - 1.0));  // half the stretch
    }
    k.add_frame(tracked, mf);
  }
  return k.changes();
}

// The three parts labelled as the steps would leave them: the still part static, the other two
// rigid.
std::vector<KindChange> surface_kinds(double rate, int frames = 6) {
  std::vector<int> labels;
  for (const auto& v : bumpy_tube().V) labels.push_back(part_of(v));
  return surface_kinds(rate, labels, {{0, ClusterKind::static_}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}},
                       frames);
}

std::map<int, ClusterKind> by_cluster(const std::vector<KindChange>& changes) {
  std::map<int, ClusterKind> out;
  for (const auto& c : changes) out[c.cluster] = c.to;
  return out;
}
}  // namespace

TEST_CASE("A growing part the tracking follows by half is stretched on the surfaces; the part it carries stays rigid",
          "[surface]") {
  const auto changes = surface_kinds(0.08);
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].cluster == 1);
  CHECK(changes[0].to == ClusterKind::stretched);
  CHECK(changes[0].ratio < 0.05);
}

TEST_CASE("A part that grows only over the last frames is stretched on rough surfaces: the frames at rest do not count",
          "[surface]") {
  // Twelve frames of rough surfaces, the middle part growing from frame 9: at frames 1-8 both
  // fits lie on the roughness alike. Summed over all twelve (before the kind was read only at the
  // frames where the cluster moved) they kept it rigid; read at the four it moved, 0.09.
  std::vector<int> labels;
  for (const auto& v : bumpy_tube().V) labels.push_back(part_of(v));
  const auto changes = surface_kinds(0.08, labels, {{0, ClusterKind::static_}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}},
                                     12, 0.008, false, 8);
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].cluster == 1);
  CHECK(changes[0].to == ClusterKind::stretched);
}

TEST_CASE("A shrinking part is not read as stretched on the surfaces (a collapse would look the same)", "[surface]") {
  CHECK(surface_kinds(-0.05).empty());
}

TEST_CASE("No part moves: the parts left rigid are static on the surfaces, none stretched", "[surface]") {
  const auto changes = surface_kinds(0.0);
  REQUIRE(changes.size() == 2);
  for (const auto& c : changes) {
    CHECK(c.to == ClusterKind::static_);
    CHECK(c.read == "surfaces");
  }
}

TEST_CASE("A still end the tracking drags along is static on the surfaces; the parts that move are not",
          "[surface]") {
  // The still part cut in two by the steps: its end (0.5 <= x < 1) labelled rigid, its tracked
  // positions dragged along x by half the step's stretch of its neighbour, as the matching's bias
  // drags it; the surfaces leave it in place. The growing part and the one it carries stay as
  // they are (the first found stretched).
  const TriangleMesh m0 = bumpy_tube();
  std::vector<int> labels;
  for (const auto& v : m0.V) labels.push_back(v.x() < 0.5 ? 3 : part_of(v));
  const std::map<int, ClusterKind> kinds{
      {3, ClusterKind::static_}, {0, ClusterKind::rigid}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}};
  SurfaceKinds k(labels, kinds, m0.V, 0.01, 6);
  for (int f : k.frames()) {
    TriangleMesh mf = m0;
    std::vector<Eigen::Vector3d> tracked(m0.V.size());
    for (std::size_t v = 0; v < m0.V.size(); ++v) {
      mf.V[v] = stretched(m0.V[v], 1.0 + 0.08 * f);
      tracked[v] = stretched(m0.V[v], 1.0 + 0.04 * f);
      if (labels[v] == 0) tracked[v].x() += 0.01 * f;  // dragged
    }
    k.add_frame(tracked, mf);
  }
  std::map<int, ClusterKind> changed;
  for (const auto& c : k.changes()) changed[c.cluster] = c.to;
  CHECK(changed.size() == 2);
  CHECK(changed[0] == ClusterKind::static_);
  CHECK(changed[1] == ClusterKind::stretched);
  CHECK(changed.count(2) == 0);
}

TEST_CASE("A still cluster holding a few moving vertices is static on the surfaces", "[surface]") {
  // The still part's cluster, left rigid, also holds the carried part's last two rings (x >=
  // 2.95, 48 of its 528 vertices: a neighbour's, as the steps' boundaries leave them before the
  // relaxation). Those slide 0.48 along the bumpy tube, off its surface by up to 0.1 (10
  // t_transf), and the two fits take some of that up (the mean squared distance at rest reads
  // 7.3 x the better fit's); the stillness is read on the typical point (1.4), not on those.
  // The frames are rough, as a capture is: off the exact surface by up to 0.003.
  std::vector<int> labels;
  for (const auto& v : bumpy_tube().V) labels.push_back(v.x() >= 2.95 - 1e-9 ? 0 : part_of(v));
  auto changed = by_cluster(surface_kinds(
      0.08, labels, {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}}, 6, 0.003));
  CHECK(changed.size() == 2);
  CHECK(changed[0] == ClusterKind::static_);
  CHECK(changed[1] == ClusterKind::stretched);
}

TEST_CASE("Stretched clusters are read on the surfaces too: a still one is static, a carried one rigid", "[surface]") {
  // As a stretch merge over drifting tracked positions can leave them: the still part and the
  // carried part stretched. The growing part, stretched, stays so.
  std::vector<int> labels;
  for (const auto& v : bumpy_tube().V) labels.push_back(part_of(v));
  auto changed = by_cluster(surface_kinds(
      0.08, labels, {{0, ClusterKind::stretched}, {1, ClusterKind::stretched}, {2, ClusterKind::stretched}}));
  CHECK(changed.size() == 2);
  CHECK(changed[0] == ClusterKind::static_);
  CHECK(changed[2] == ClusterKind::rigid);
  CHECK(changed.count(1) == 0);
}

TEST_CASE("The stillness test alone finds the still cluster static and changes nothing else", "[surface]") {
  std::vector<int> labels;
  for (const auto& v : bumpy_tube().V) labels.push_back(part_of(v));
  const std::map<int, ClusterKind> rigid{{0, ClusterKind::rigid}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}};
  auto alone = by_cluster(surface_kinds(0.08, labels, rigid, 6, 0.0, true));
  CHECK(alone.size() == 1);
  CHECK(alone[0] == ClusterKind::static_);
  auto all = by_cluster(surface_kinds(0.08, labels, rigid));  // the growing part stretched as well
  CHECK(all.size() == 2);
  CHECK(all[1] == ClusterKind::stretched);
}

TEST_CASE("SurfaceKinds fits at most kMaxFrames frames, the last among them", "[surface]") {
  // 30 frames of a part that grows only at the last one: still found.
  const TriangleMesh m0 = bumpy_tube(30, 12);
  std::vector<int> labels;
  for (const auto& v : m0.V) labels.push_back(part_of(v));
  SurfaceKinds k(labels, {{0, ClusterKind::static_}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}}, m0.V, 0.01,
                 30);
  REQUIRE(k.frames().size() == static_cast<std::size_t>(SurfaceKinds::kMaxFrames));
  CHECK(k.frames().front() >= 1);
  CHECK(k.frames().back() == 30);
  for (int f : k.frames()) {
    TriangleMesh mf = m0;
    std::vector<Eigen::Vector3d> tracked = m0.V;
    for (auto& v : mf.V) v = stretched(v, f == 30 ? 1.4 : 1.0);
    for (auto& v : tracked) v = stretched(v, f == 30 ? 1.2 : 1.0);
    k.add_frame(tracked, mf);
  }
  const auto changes = k.changes();
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].cluster == 1);
}

TEST_CASE("SurfaceMisfit: the segmentation that is the parts leaves the fewest vertices off the surfaces",
          "[surface][stride]") {
  // The still part, the part growing by 0.08 a frame and the part it carries, segmented three
  // ways: as the parts; the growing part called rigid; the two moving parts one rigid cluster.
  const TriangleMesh m0 = bumpy_tube();
  std::vector<int> parts, merged;
  for (const auto& v : m0.V) {
    parts.push_back(part_of(v));
    merged.push_back(std::min(part_of(v), 1));
  }
  const std::map<int, ClusterKind> right{{0, ClusterKind::static_}, {1, ClusterKind::stretched}, {2, ClusterKind::rigid}};
  const std::map<int, ClusterKind> rigid{{0, ClusterKind::static_}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}};
  const std::map<int, ClusterKind> one{{0, ClusterKind::static_}, {1, ClusterKind::rigid}};
  SurfaceMisfit misfit({parts, parts, merged}, {right, rigid, one}, m0.V, 0.01, 5);
  REQUIRE(misfit.frames() == std::vector<int>{1, 2, 3, 4, 5});
  for (int f : misfit.frames()) {
    TriangleMesh mf = m0;
    for (auto& v : mf.V) v = stretched(v, 1.0 + 0.08 * f);
    misfit.add_frame(mf.V, mf);  // tracked exactly
  }
  const std::vector<double> e = misfit.errors();
  REQUIRE(e.size() == 3);
  // As the parts: no vertex off, read as one sampled vertex at one frame (the floor).
  CHECK(e[0] > 0.0);
  CHECK(e[0] < 1e-3);
  CHECK(e[1] > 10.0 * e[0]);  // a rigid fit cannot follow the growth
  CHECK(e[2] > e[1]);         // nor one rigid motion the two moving parts
  CHECK(e[2] < 1.0);
}

TEST_CASE("SurfaceMisfit reads a static cluster where it lies, and every segmentation at the same frames",
          "[surface][stride]") {
  const TriangleMesh m0 = bumpy_tube(30, 12);
  std::vector<int> all(m0.V.size(), 7);
  SurfaceMisfit misfit({all, all}, {{{7, ClusterKind::static_}}, {{7, ClusterKind::rigid}}}, m0.V, 0.01, 40);
  REQUIRE(misfit.frames().size() == static_cast<std::size_t>(SurfaceKinds::kMaxFrames));
  CHECK(misfit.frames().back() == 40);
  for (int f : misfit.frames()) {
    TriangleMesh mf = m0;
    for (auto& v : mf.V) v += Eigen::Vector3d(0.0, 0.05 * f, 0.0);  // the whole tube translates
    misfit.add_frame(mf.V, mf);
  }
  const std::vector<double> e = misfit.errors();
  CHECK(e[0] > 0.5);   // left where it was, most of it is off the moved surface
  CHECK(e[1] < 1e-3);  // the rigid fit follows it
}
