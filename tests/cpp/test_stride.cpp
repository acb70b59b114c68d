// The stride of a dynamic mesh (segmentation/stride.h) on hand-checkable frames.
#include <catch2/catch.hpp>

#include "meshseq/segmentation/stride.h"

using namespace meshseq;

namespace {
// Four points: two still (0, 1) and two (2, 3) that move along x by `speed` a frame.
std::vector<Eigen::Vector3d> points_at(std::size_t f, double speed) {
  const double x = speed * static_cast<double>(f);
  return {{0, 0, 0}, {0, 1, 0}, {1 + x, 0, 0}, {1 + x, 1, 0}};
}
}  // namespace

TEST_CASE("A stride keeps every k-th frame and the last, and leaves at least four steps", "[stride]") {
  CHECK(stride_frames(6, 2) == std::vector<int>{0, 2, 4, 5});
  CHECK(stride_frames(5, 2) == std::vector<int>{0, 2, 4});
  CHECK(stride_frames(3, 1) == std::vector<int>{0, 1, 2});
  CHECK(strides(12) == std::vector<int>{1, 2});     // 11 steps: 5 at k = 2, 2 at k = 4
  CHECK(strides(9) == std::vector<int>{1, 2});      // 8 steps: 4 at k = 2
  CHECK(strides(8) == std::vector<int>{1});
  CHECK(strides(300).back() == 64);                 // 299 / 64 = 4 steps
  CHECK(spread(0, 10, 3) == std::vector<std::size_t>{0, 5, 10});
  CHECK(spread(1, 2, 8) == std::vector<std::size_t>{1, 2});
}

TEST_CASE("Longer steps are tried only when one step misses what a longer one sees", "[stride]") {
  // Half the points move 0.1 a frame: over one step under t_static = 0.25, over three above.
  const FrameVertices slow = [](std::size_t f) { return points_at(f, 0.1); };
  const StrideGate g = strides_worth_trying(slow, 40, 0.25);
  CHECK(g.longest == 8);
  CHECK(g.seen == 0.0);
  CHECK(g.over == Approx(0.5));
  CHECK(g.try_strides);
  // The same points moving 1 a frame: one step sees all of it.
  const FrameVertices fast = [](std::size_t f) { return points_at(f, 1.0); };
  const StrideGate h = strides_worth_trying(fast, 40, 0.25);
  CHECK(h.seen == Approx(0.5));
  CHECK_FALSE(h.try_strides);
  CHECK(stride_without_tries(h, 40).k == 1);
  CHECK(stride_without_tries(StrideGate{}, 8).how.find("no longer step") != std::string::npos);
}

TEST_CASE("A segmentation's error from frame 0 is zero when its clusters are the parts", "[stride]") {
  const FrameVertices at = [](std::size_t f) { return points_at(f, 0.1); };
  const std::vector<int> parts{0, 0, 1, 1}, one{0, 0, 0, 0};
  const std::map<int, ClusterKind> right{{0, ClusterKind::static_}, {1, ClusterKind::rigid}};
  const std::map<int, ClusterKind> still{{0, ClusterKind::static_}, {1, ClusterKind::static_}};
  const std::map<int, ClusterKind> whole{{0, ClusterKind::rigid}};
  const auto e = sequence_errors(at, 5, {parts, parts, one}, {right, still, whole});
  CHECK(e[0] == Approx(0.0).margin(1e-12));
  // Static moving points: their displacement from frame 0, 0.1 f, over frames 1-4, of 4 points.
  CHECK(e[1] == Approx(2.0 * (0.01 + 0.04 + 0.09 + 0.16) / 16.0));
  CHECK(e[2] > 1e-4);
}

TEST_CASE("The smallest stride within twice the best error wins", "[stride]") {
  StrideGate g;
  g.try_strides = true;
  CHECK(pick_stride(g, {1, 2, 4, 8}, {1.0, 0.011, 0.006, 0.005}, 1.0).k == 4);
  CHECK(pick_stride(g, {1, 2, 4}, {1.3, 1.0, 1.2}, 1.0).k == 1);
  const StrideChoice c = pick_stride(g, {1, 2}, {4.0, 1.0}, 2.0);
  CHECK(c.k == 2);
  CHECK(c.how.rfind("2: ", 0) == 0);
  CHECK(c.how.find("k = 1: 1, k = 2: 0.25") != std::string::npos);  // errors / diagonal^2
}

TEST_CASE("A registered sequence takes the smallest stride within twice the best share off its surfaces", "[stride]") {
  // The shares of the 40-frame noisy tubes of seeds 1 and 3 (docs/method.md).
  CHECK(pick_registered_stride({1, 2, 4, 8}, {0.0408, 0.0297, 0.0104, 0.138}).k == 4);
  CHECK(pick_registered_stride({1, 2, 4, 8}, {0.0138, 0.0114, 0.0098, 0.0136}).k == 1);
  const StrideChoice c = pick_registered_stride({1, 2}, {0.02, 0.005});
  CHECK(c.k == 2);
  CHECK(c.how.rfind("2: ", 0) == 0);
  CHECK(c.how.find("k = 1: 0.02, k = 2: 0.005") != std::string::npos);
}
