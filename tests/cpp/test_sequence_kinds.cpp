// SequenceKinds on a strip whose far end (x > 6) stretches along x about x = 6 by 3 % a frame
// while the near end turns about the line x = 0: labelled rigid (as the steps leave a slow
// stretch), the far end is found stretched over the sequence; the turning end, and a far end
// that only translates, stay rigid.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <random>

#include "meshes.h"
#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/sequence_kinds.h"

using namespace meshseq;

namespace {
std::vector<KindChange> kinds_of_strip(double stretch_rate) {
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 6 ? 0 : 1;
  SequenceKinds k(labels, {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}}, m.V, 0.05);
  for (int f = 1; f <= 6; ++f) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.05 * f, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::vector<Eigen::Vector3d> X = m.V;
    for (auto& x : X) {
      if (x.x() > 6) x.x() = 6 + (1 + stretch_rate * f) * (x.x() - 6) + 0.1 * f;
      else x = R * x;
    }
    k.add_frame(X);
  }
  return k.changes();
}
}  // namespace

TEST_CASE("A slowly stretching part is stretched over the sequence, a turning one stays rigid", "[kinds]") {
  const auto changes = kinds_of_strip(0.03);
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].cluster == 1);
  CHECK(changes[0].to == ClusterKind::stretched);
  CHECK(changes[0].ratio == Approx(0.0).margin(1e-9));  // the stretch is exact
}

TEST_CASE("A part that only translates is not stretched", "[kinds]") {
  CHECK(kinds_of_strip(0.0).empty());
}

namespace {
// A strip in two clusters, both labelled rigid: the far one (x > 6) jitters, translated by
// `shift` along y, alternately up and down; the near one translates by 10 x shift a frame.
std::vector<KindChange> kinds_of_jitter(double shift, double t_static, int frames) {
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 6 ? 0 : 1;
  SequenceKinds k(labels, {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}}, m.V, 0.05, t_static);
  for (int f = 1; f <= frames; ++f) {
    const double sign = f % 2 ? 1.0 : -1.0;
    std::vector<Eigen::Vector3d> X = m.V;
    for (auto& x : X) x += x.x() > 6 ? Eigen::Vector3d(0, sign * shift, 0) : Eigen::Vector3d(10 * shift * f, 0, 0);
    k.add_frame(X);
  }
  return k.changes();
}
}  // namespace

TEST_CASE("A rigid cluster that never moves by more than t_static is static over the sequence", "[kinds]") {
  const auto changes = kinds_of_jitter(0.01, 0.02, 6);
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].cluster == 1);
  CHECK(changes[0].to == ClusterKind::static_);
  CHECK(changes[0].ratio == Approx(0.5).epsilon(1e-9));  // RMS displacement 0.01 of 0.02
}

TEST_CASE("A cluster that moves by t_static or more at one frame stays rigid", "[kinds]") {
  CHECK(kinds_of_jitter(0.02, 0.02, 6).empty());
  CHECK(kinds_of_jitter(0.01, 0.0, 6).empty());  // t_static 0: the static rule is off
  CHECK(kinds_of_jitter(0.01, 0.02, 0).empty()); // no frame: nothing is known
}

namespace {
// A strip 40 x 6 in two rigid clusters: the far one (x > 20) stretches along x about x = 20 by
// `rate` a frame from frame `from` on, the near one turns about z, over `frames` frames. Every
// position carries an error of its own (Gaussian, sigma per coordinate, seed `seed`), as the
// tracking's nearest-vertex snapping gives a registered sequence's vertices. adjacency: fit on
// positions averaged within the clusters; t_static: SequenceKinds' (0: every frame read).
struct JitteredStretch {
  double sigma;
  bool adjacency = false;
  int frames = 6;
  double rate = 0.02;
  int from = 0;
  double t_static = 0.0;
  unsigned seed = 7;
};
std::vector<KindChange> kinds_of(const JitteredStretch& s) {
  const TriangleMesh m = test::grid(40, 6);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 20 ? 0 : 1;
  const Adjacency adj(m.V.size(), m.F);
  SequenceKinds k(labels, {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}}, m.V, 0.05, s.t_static,
                  s.adjacency ? &adj : nullptr);
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> error(0.0, s.sigma);
  for (int f = 1; f <= s.frames; ++f) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.02 * f, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::vector<Eigen::Vector3d> X = m.V;
    for (auto& x : X) {
      if (x.x() > 20) x.x() = 20 + (1 + s.rate * std::max(0, f - s.from)) * (x.x() - 20);
      else x = R * x;
      x += Eigen::Vector3d(error(rng), error(rng), error(rng));
    }
    k.add_frame(X);
  }
  return k.changes();
}
std::vector<KindChange> kinds_of_jittered_stretch(double sigma, bool adjacency) {
  return kinds_of(JitteredStretch{sigma, adjacency});
}
}  // namespace

TEST_CASE("Averaged within its cluster, a stretch shows through each vertex's own error", "[kinds]") {
  // As the vertices are, the error both fits share pulls the ratio over a quarter.
  const auto raw = kinds_of_jittered_stretch(0.3, false);
  CHECK(raw.empty());
  // Averaged over two rings, the stretch is found; the turning cluster stays rigid.
  const auto averaged = kinds_of_jittered_stretch(0.3, true);
  REQUIRE(averaged.size() == 1);
  CHECK(averaged[0].cluster == 1);
  CHECK(averaged[0].to == ClusterKind::stretched);
  CHECK(averaged[0].ratio < 0.25);
  // Without the error, averaging changes nothing: the exact stretch is found either way.
  for (bool a : {false, true}) {
    const auto exact = kinds_of_jittered_stretch(0.0, a);
    REQUIRE(exact.size() == 1);
    CHECK(exact[0].ratio == Approx(0.0).margin(1e-9));
  }
}

TEST_CASE("A part that stretches over the last frames only is stretched: the frames it rests do not count", "[kinds]") {
  // The strip over 12 frames, its far half at rest until frame 9, then stretching by 4 % a frame.
  // Resting until frame 9, its fits at frames 1-9 lie on the error alike; summed in (as with
  // t_static 0, which reads every frame) they keep the ratio over a quarter.
  const auto every = kinds_of(JitteredStretch{0.1, false, 12, 0.04, 9, 0.0, 11});
  CHECK(every.empty());
  // Read at the frames where it moved by over t_static (three times the error), it is stretched.
  const auto moving = kinds_of(JitteredStretch{0.1, false, 12, 0.04, 9, 0.3, 11});
  REQUIRE(moving.size() == 1);
  CHECK(moving[0].cluster == 1);
  CHECK(moving[0].to == ClusterKind::stretched);
  CHECK(moving[0].ratio < 0.25);
}

TEST_CASE("With still_only, a stretched cluster that never moves is static; one that stretches is left", "[kinds]") {
  // The strip's near half still, labelled stretched (as a split leaves its parent's kind on a
  // still side); the far half stretching, labelled stretched.
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 6 ? 0 : 1;
  const std::map<int, ClusterKind> kinds = {{0, ClusterKind::stretched}, {1, ClusterKind::stretched}};
  for (bool still_only : {false, true}) {
    SequenceKinds k(labels, kinds, m.V, 0.05, 0.01, nullptr, still_only);
    for (int f = 1; f <= 6; ++f) {
      std::vector<Eigen::Vector3d> X = m.V;
      for (auto& x : X)
        if (x.x() > 6) x.x() = 6 + (1 + 0.03 * f) * (x.x() - 6);
      k.add_frame(X);
    }
    const auto changes = k.changes();
    if (!still_only) {
      CHECK(changes.empty());
      continue;
    }
    REQUIRE(changes.size() == 1);
    CHECK(changes[0].cluster == 0);
    CHECK(changes[0].to == ClusterKind::static_);
  }
}
