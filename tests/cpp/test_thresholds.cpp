// Data-derived thresholds on a grid whose displacements are known noise.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "meshes.h"
#include "meshseq/segmentation/thresholds.h"

using namespace meshseq;

namespace {
// Steps of a grid that does not move, with a registration-like error: every vertex of a step
// shares one Gaussian offset (a smooth error, sigma per coordinate), drawn anew at each step.
std::vector<Eigen::Vector3d> shifted(std::size_t n, std::mt19937_64& rng, double sigma) {
  std::normal_distribution<double> g(0.0, sigma);
  const Eigen::Vector3d t(g(rng), g(rng), g(rng));
  return std::vector<Eigen::Vector3d>(n, t);
}
}  // namespace

TEST_CASE("Per-vertex noise sets t_static, a smooth error it cannot see does not", "[thresholds]") {
  const TriangleMesh m = test::grid(30, 30);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 0.01);
  ThresholdEstimator noisy(m);
  std::vector<double> lengths;
  for (int step = 0; step < 5; ++step) {
    std::vector<Eigen::Vector3d> D(m.V.size());
    for (auto& d : D) {
      d = Eigen::Vector3d(g(rng), g(rng), g(rng));
      lengths.push_back(d.norm());
    }
    noisy.add_step(m.V, D);
  }
  const Thresholds a = noisy.estimate();
  CHECK(a.temporal == 0.0);
  CHECK(a.vertex_steps == Approx(5.0 * static_cast<double>(m.V.size())));
  CHECK(a.t_static == Approx(a.noise_factor * a.noise));
  CHECK(a.noise > 0.01);  // |D_v - mean of ~6 neighbours| of sigma 0.01 per coordinate
  CHECK(a.noise < 0.03);
  // t_static is what a still vertex passes about once in all the vertex-steps (4805 here), and
  // not much more: at 80 % of it several do.
  auto above = [&](double x) { return std::count_if(lengths.begin(), lengths.end(), [&](double l) { return l > x; }); };
  CHECK(above(a.t_static) <= 5);
  CHECK(above(0.8 * a.t_static) >= 2);

  ThresholdEstimator smooth(m);  // a dynamic mesh: the offsets are the motion
  for (int step = 0; step < 5; ++step) smooth.add_step(m.V, shifted(m.V.size(), rng, 0.01));
  CHECK(smooth.estimate().noise == Approx(0.0).margin(1e-12));
}

TEST_CASE("A registered sequence's error, independent between pairs, sets t_static from the steps", "[thresholds]") {
  const TriangleMesh m = test::grid(20, 20);
  std::mt19937_64 rng(5);
  const double sigma = 0.01;
  ThresholdEstimator est(m, /*registered=*/true);
  std::vector<double> lengths;
  for (int step = 0; step < 400; ++step) {
    const auto D = shifted(m.V.size(), rng, sigma);
    lengths.push_back(D[0].norm());
    est.add_step(m.V, D);
  }
  const Thresholds t = est.estimate();
  CHECK(t.registered);
  CHECK(t.noise == Approx(0.0).margin(1e-12));
  // The median of |e_i - e_(i-1)| for Gaussian e of sigma per coordinate: 1.538 sqrt 2 sigma.
  CHECK(t.temporal == Approx(1.538 * std::sqrt(2.0) * sigma).epsilon(0.1));
  CHECK(t.temporal_plain == 0.0);  // no turn to take out
  CHECK(t.t_static == Approx(1.285 * t.temporal));
  // ... so that about 95 % of the still steps pass the static test.
  const double passed =
      static_cast<double>(std::count_if(lengths.begin(), lengths.end(), [&](double x) { return x < t.t_static; })) /
      static_cast<double>(lengths.size());
  CHECK(passed > 0.90);
  CHECK(passed < 0.99);
  CHECK(t.t_transf >= t.t_static);
}

TEST_CASE("A registered object turning as a whole reads the error, not the turn", "[thresholds]") {
  // The grid of the case above turns by 20 degrees a step about z through its centre, with the
  // same error: |D_i - D_(i-1)| reads the turn (2 sin 10 degrees |D|, |D| up to 5 against an
  // error of 0.01); the turned difference reads the error.
  const TriangleMesh m = test::grid(20, 20);
  std::mt19937_64 rng(5);
  const double sigma = 0.01;
  const Eigen::Vector3d centre(10, 10, 0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(20.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ThresholdEstimator est(m, /*registered=*/true);
  std::vector<Eigen::Vector3d> X = m.V;
  for (int step = 0; step < 400; ++step) {
    auto D = shifted(m.V.size(), rng, sigma);
    for (std::size_t v = 0; v < X.size(); ++v) D[v] += centre + R * (X[v] - centre) - X[v];
    est.add_step(X, D);
    for (std::size_t v = 0; v < X.size(); ++v) X[v] = centre + R * (X[v] - centre);  // the true path
  }
  const Thresholds t = est.estimate();
  CHECK(t.temporal_plain > 50.0 * sigma);
  CHECK(t.temporal == Approx(1.538 * std::sqrt(2.0) * sigma).epsilon(0.15));
  CHECK(t.t_static == Approx(1.285 * t.temporal));
}

TEST_CASE("The noise factor is the Maxwell level passed once in N vertex-steps", "[thresholds]") {
  // x_N for N = 10^6 is 5.5376 (P(|e| > 5.5376 sigma) = 1e-6 for a 3-D Gaussian: scipy.stats.chi(3)); with 6 neighbours
  // noise = 1.5382 sqrt(7/6) sigma_D.
  CHECK(ThresholdEstimator::noise_factor(1e6, 1.0 / 6.0) == Approx(5.5376 / (1.5382 * std::sqrt(7.0 / 6.0))).epsilon(1e-3));
  CHECK(ThresholdEstimator::noise_factor(1e4, 1.0 / 6.0) < ThresholdEstimator::noise_factor(1e6, 1.0 / 6.0));
}
