// SequenceDates on a strip of two clusters over five steps: x <= 4 (cluster 0, first step
// `parent_first`) translates by (0, 0, 1) a step; x > 4 (cluster 1, its child, cut at step 3)
// moves with it and, from step `from` on, by an extra (0, 0, extra) a step. With a step error
// of a, the child's r at those steps is extra / (a sqrt 2): when that exceeds the limit the
// child is dated from `from` (not before its parent's first step), else it keeps step 3. With
// `gap`, the columns 4 < x <= 6 are a third cluster (2, moving with 0), so the child does not
// border its parent.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "meshes.h"
#include "meshseq/segmentation/sequence_dates.h"

using namespace meshseq;

namespace {
constexpr double kError = 0.02;

std::vector<DateChange> run(double extra, int from, int parent_first, int parent = 0, bool gap = false) {
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 4 ? 0 : gap && m.V[v].x() <= 6 ? 2 : 1;
  SequenceDates d(Adjacency(m.V.size(), m.F), labels,
                  {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}},
                  {{0, parent_first}, {1, 3}, {2, 0}}, {{0, -1}, {1, parent}, {2, -1}}, kError, 1.0);
  std::vector<Eigen::Vector3d> X = m.V;
  for (int step = 0; step < 5; ++step) {
    std::vector<Eigen::Vector3d> D(X.size(), Eigen::Vector3d(0, 0, 1));
    for (std::size_t v = 0; v < X.size(); ++v)
      if (labels[v] == 1 && step >= from) D[v].z() += extra;
    d.add_step(X, D);
    for (std::size_t v = 0; v < X.size(); ++v) X[v] += D[v];
  }
  return d.dates();
}
}  // namespace

TEST_CASE("A child whose motion parted from its parent's before its cut is dated from there", "[dates]") {
  const auto d = run(3.0 * kError * std::sqrt(2.0), 1, 0);
  REQUIRE(d.size() == 1);
  CHECK(d[0].cluster == 1);
  CHECK(d[0].from == 3);
  CHECK(d[0].to == 1);  // at step 0 the two moved alike
  CHECK(d[0].ratio == Approx(3.0).epsilon(1e-9));
}

TEST_CASE("A child is not dated before its parent's first step", "[dates]") {
  const auto d = run(3.0 * kError * std::sqrt(2.0), 0, 2);
  REQUIRE(d.size() == 1);
  CHECK(d[0].to == 2);
}

TEST_CASE("A difference within the steps' error, or no final parent, keeps the date", "[dates]") {
  CHECK(run(0.5 * kError * std::sqrt(2.0), 0, 0).empty());
  CHECK(run(3.0 * kError * std::sqrt(2.0), 0, 0, 7).empty());  // parent 7 is not a final cluster
  CHECK(run(3.0 * kError * std::sqrt(2.0), 0, 0, -1).empty());
}

TEST_CASE("A child that does not border its parent keeps its date", "[dates]") {
  REQUIRE(run(3.0 * kError * std::sqrt(2.0), 0, 0, 0, false).size() == 1);
  CHECK(run(3.0 * kError * std::sqrt(2.0), 0, 0, 0, true).empty());
}
