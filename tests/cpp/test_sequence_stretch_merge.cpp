// SequenceStretchMerge on a strip over six frames: x <= 4 static; 4 < x <= 8 stretching along
// x about x = 4 by 5 % a frame, labelled as two rigid slices (x <= 6, x > 6), as the steps cut
// a slow stretch; x > 8 pushed along by the stretch and turning about its joint. The slices
// merge into one stretched cluster; the turning end and the static part stay apart; two
// slices of a part that only turns do not merge here (that is SequenceMerge's case). And on a
// strip that moves as a whole, its still end (rigid then) stays apart from the stretching part.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "meshes.h"
#include "meshseq/segmentation/sequence_stretch_merge.h"

using namespace meshseq;

namespace {
// Position at frame f of strip point x; stretch: the rate of the middle part.
Eigen::Vector3d at(const Eigen::Vector3d& x, int f, double stretch) {
  if (x.x() <= 4) return x;
  if (x.x() <= 8) return {4 + (1 + stretch * f) * (x.x() - 4), x.y(), x.z()};
  const Eigen::Vector3d joint(8 + 4 * stretch * f, 0, 0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.05 * f, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return joint + R * (x - Eigen::Vector3d(8, 0, 0));
}

SequenceStretchMerge run(double stretch, std::vector<int>& labels) {
  const TriangleMesh m = test::grid(12, 2);
  labels.assign(m.V.size(), 0);
  for (std::size_t v = 0; v < m.V.size(); ++v) {
    const double x = m.V[v].x();
    labels[v] = x <= 4 ? 0 : x <= 6 ? 1 : x <= 8 ? 2 : 3;
  }
  const std::map<int, ClusterKind> kinds{
      {0, ClusterKind::static_}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}, {3, ClusterKind::rigid}};
  SequenceStretchMerge s(Adjacency(m.V.size(), m.F), labels, kinds, {{0, 0}, {1, 1}, {2, 1}, {3, 2}}, m.V);
  std::vector<Eigen::Vector3d> X = m.V;
  for (int f = 1; f <= 6; ++f) {
    std::vector<Eigen::Vector3d> Y(X.size()), D(X.size());
    for (std::size_t v = 0; v < X.size(); ++v) {
      Y[v] = at(m.V[v], f, stretch);
      D[v] = Y[v] - X[v];
    }
    s.add_step(X, D);
    s.add_frame(Y);
    X = Y;
  }
  return s;
}
}  // namespace

TEST_CASE("Slices of a stretched part merge into one stretched cluster", "[stretch-merge]") {
  std::vector<int> labels;
  SequenceStretchMerge s = run(0.05, labels);
  const auto merges = s.merge();
  REQUIRE(merges.size() == 1);
  CHECK(merges[0].cluster == 2);
  CHECK(merges[0].into == 1);
  CHECK(merges[0].ratio == Approx(0.0).margin(1e-9));  // one stretch is exact
  REQUIRE(s.kinds().size() == 1);
  CHECK(s.kinds()[0].cluster == 1);
  CHECK(s.kinds()[0].to == ClusterKind::stretched);
  for (std::size_t v = 0; v < labels.size(); ++v) CHECK(s.labels()[v] == (labels[v] == 2 ? 1 : labels[v]));
}

TEST_CASE("Slices that only move rigidly are not made stretched", "[stretch-merge]") {
  std::vector<int> labels;
  SequenceStretchMerge s = run(0.0, labels);  // the middle part does not move: its slices rigid
  CHECK(s.merge().empty());
  CHECK(s.kinds().empty());
}

TEST_CASE("A part that moves rigidly is not merged with a stretching neighbour", "[stretch-merge]") {
  // The whole strip moves by (0.1, 0.05, 0) a frame, as a captured object carried along: its
  // still end (x <= 4) is then a rigid cluster. The middle (4 < x <= 8) stretches about x = 4
  // by 5 % a frame and is one rigid cluster, as when the steps did not see its stretch. One
  // stretch of the two fits them better than their rigid motions do (the old test merged
  // them), but far worse than a stretch of the middle alone.
  const TriangleMesh m = test::grid(8, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 4 ? 0 : 1;
  SequenceStretchMerge s(Adjacency(m.V.size(), m.F), labels, {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}},
                         {{0, 0}, {1, 1}}, m.V);
  std::vector<Eigen::Vector3d> X = m.V;
  for (int f = 1; f <= 6; ++f) {
    std::vector<Eigen::Vector3d> Y(X.size()), D(X.size());
    for (std::size_t v = 0; v < X.size(); ++v) {
      const Eigen::Vector3d& x = m.V[v];
      Y[v] = Eigen::Vector3d(x.x() <= 4 ? x.x() : 4 + (1 + 0.05 * f) * (x.x() - 4), x.y(), x.z()) +
             f * Eigen::Vector3d(0.1, 0.05, 0.0);
      D[v] = Y[v] - X[v];
    }
    s.add_step(X, D);
    s.add_frame(Y);
    X = Y;
  }
  CHECK(s.merge().empty());
  CHECK(s.kinds().empty());
  CHECK(s.labels() == labels);
}
