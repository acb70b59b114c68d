// SequenceMerge on a strip of three clusters over five steps: x <= 4 static, 4 < x <= 7 also
// static but shifted at the first step by an error of size b (as a registration's smooth error
// cuts a region off), x > 7 turning about the line x = 7 by 0.05 rad a step. With a step error
// of a, the shifted cluster's ratio is b / (a sqrt 2): it merges into the static one when that
// is below the limit; the turning end never does. The same shift at the last step, counted from
// frame 0, reads b / (a sqrt 10); over its own step (windows, a dynamic mesh) b / (a sqrt 2).
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "meshes.h"
#include "meshseq/segmentation/sequence_merge.h"

using namespace meshseq;

namespace {
constexpr double kError = 0.02;

std::vector<int> strip_labels(const TriangleMesh& m) {
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 4 ? 0 : m.V[v].x() <= 7 ? 1 : 2;
  return labels;
}

SequenceMerge run(const TriangleMesh& m, double shift, std::map<int, ClusterKind> kinds, int shift_step = 0,
                  bool windows = false) {
  const std::vector<int> labels = strip_labels(m);
  SequenceMerge s(Adjacency(m.V.size(), m.F), labels, std::move(kinds), {{0, 0}, {1, 1}, {2, 2}}, m.V, kError, 1.0,
                  windows);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).toRotationMatrix();
  std::vector<Eigen::Vector3d> X = m.V;
  for (int step = 0; step < 5; ++step) {
    std::vector<Eigen::Vector3d> D(X.size(), Eigen::Vector3d::Zero());
    for (std::size_t v = 0; v < X.size(); ++v) {
      if (labels[v] == 2) {
        const Eigen::Vector3d c(7.0, X[v].y(), 0.0);
        D[v] = R * (X[v] - c) + c - X[v];
      } else if (labels[v] == 1 && step == shift_step) {
        D[v] = Eigen::Vector3d(0.0, 0.0, shift);
      }
    }
    s.add_step(X, D);
    for (std::size_t v = 0; v < X.size(); ++v) X[v] += D[v];
  }
  return s;
}

const std::map<int, ClusterKind> kKinds{{0, ClusterKind::static_}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}};
}  // namespace

TEST_CASE("A cluster cut off by one step's error merges back, a turning end stays", "[merge]") {
  const TriangleMesh m = test::grid(12, 2);
  SequenceMerge s = run(m, kError, kKinds);
  const auto merges = s.merge();
  REQUIRE(merges.size() == 1);
  CHECK(merges[0].cluster == 1);
  CHECK(merges[0].into == 0);  // the cluster born first keeps its id
  CHECK(merges[0].ratio == Approx(1.0 / std::sqrt(2.0)).epsilon(1e-9));
  const std::vector<int> expected = [&] {
    auto l = strip_labels(m);
    for (int& x : l) x = x == 1 ? 0 : x;
    return l;
  }();
  CHECK(s.labels() == expected);
}

TEST_CASE("A shift larger than the steps' errors could make is kept apart", "[merge]") {
  const TriangleMesh m = test::grid(12, 2);
  SequenceMerge s = run(m, 2.0 * kError, kKinds);  // ratio sqrt 2 > 1
  CHECK(s.merge().empty());
  CHECK(s.labels() == strip_labels(m));
}

TEST_CASE("Adjacent static clusters always merge", "[merge]") {
  const TriangleMesh m = test::grid(12, 2);
  SequenceMerge s = run(m, 0.0, {{0, ClusterKind::static_}, {1, ClusterKind::static_}, {2, ClusterKind::rigid}});
  const auto merges = s.merge();
  REQUIRE(merges.size() == 1);
  CHECK(merges[0].cluster == 1);
  CHECK(merges[0].into == 0);
  CHECK(merges[0].ratio == Approx(0.0).margin(1e-12));
}

TEST_CASE("A shift at the last step is held against its own step on a dynamic mesh", "[merge]") {
  const TriangleMesh m = test::grid(12, 2);
  SECTION("counted from frame 0 it is diluted by the four steps before, and merges") {
    SequenceMerge s = run(m, 2.0 * kError, kKinds, 4);
    const auto merges = s.merge();
    REQUIRE(merges.size() == 1);
    CHECK(merges[0].cluster == 1);
    CHECK(merges[0].ratio == Approx(2.0 / std::sqrt(10.0)).epsilon(1e-9));
  }
  SECTION("over the windows it reads 2 / sqrt 2 and stays apart") {
    SequenceMerge s = run(m, 2.0 * kError, kKinds, 4, true);
    CHECK(s.merge().empty());
    CHECK(s.labels() == strip_labels(m));
  }
  SECTION("a shift within one step's error still merges over the windows") {
    SequenceMerge s = run(m, kError, kKinds, 4, true);
    const auto merges = s.merge();
    REQUIRE(merges.size() == 1);
    CHECK(merges[0].ratio == Approx(1.0 / std::sqrt(2.0)).epsilon(1e-9));
  }
}

TEST_CASE("A cluster seen moving on the surfaces is kept apart from a still one", "[merge]") {
  // The shift within one step's error merges into the still cluster (first test); marked moving,
  // as the frames' own surfaces would show it, it stays apart, and the turning end too.
  const TriangleMesh m = test::grid(12, 2);
  SequenceMerge s = run(m, kError, kKinds);
  s.keep_moving({1});
  CHECK(s.merge().empty());
  CHECK(s.labels() == strip_labels(m));
  SECTION("two moving clusters still merge when one of them is marked") {
    SequenceMerge t = run(m, kError, {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}});
    t.keep_moving({1});
    const auto merges = t.merge();
    REQUIRE(merges.size() == 1);
    CHECK(merges[0].cluster == 1);
    CHECK(merges[0].into == 0);
  }
}
