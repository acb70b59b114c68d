// Horn's absolute orientation and the uniaxial stretch fit against known transforms.
#include <catch2/catch.hpp>

#include <random>

#include "meshseq/fit/horn.h"
#include "meshseq/fit/stretch_fit.h"

using namespace meshseq;

namespace {
Eigen::Matrix3d rotation(double angle, Eigen::Vector3d axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}
FitSums sums(const std::vector<Eigen::Vector3d>& X, const Eigen::Matrix3d& L, const Eigen::Vector3d& t) {
  FitSums S;
  for (const auto& x : X) S.add(x, L * x + t);
  return S;
}
bool valid_rotation(const Eigen::Matrix3d& R) {
  return R.allFinite() && (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-9 &&
         std::abs(R.determinant() - 1.0) < 1e-9;
}
}  // namespace

TEST_CASE("Horn recovers a known rotation and translation to 1e-9", "[horn]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Eigen::Vector3d> X(50);
    for (auto& x : X) x = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 3.0;
    const Eigen::Matrix3d R = rotation(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const Eigen::Vector3d t(u(rng) * 10, u(rng) * 10, u(rng) * 10);
    const Motion m = fit_rigid(sums(X, R, t));
    CHECK((m.R - R).cwiseAbs().maxCoeff() < 1e-9);
    CHECK((m.b - t).cwiseAbs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("Horn's rotation of noisy, thin and flat sets is the least-squares one", "[horn]") {
  // Whatever path finds the quaternion (the characteristic polynomial when the largest
  // eigenvalue stands apart, the iterative solver otherwise), no rotation near the answer
  // fits better: small turns about each axis only raise the squared error.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<Eigen::Vector3d> X(3 + trial % 20);
    for (auto& x : X) {
      x = Eigen::Vector3d(u(rng), u(rng), u(rng));
      if (trial % 3 == 1) x.z() *= 1e-3;               // nearly flat
      if (trial % 3 == 2) x.y() = 0.5 * x.x(), x.z() = 1e-4 * u(rng);  // nearly a line
    }
    const Eigen::Matrix3d R = rotation(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)));
    FitSums S;
    std::vector<Eigen::Vector3d> Y;
    for (const auto& x : X) {
      Y.push_back(R * x + Eigen::Vector3d(1, 2, 3) + 0.05 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
      S.add(x, Y.back());
    }
    const Motion m = fit_rigid(S);
    REQUIRE(valid_rotation(m.R));
    const auto sse = [&](const Eigen::Matrix3d& Q) {
      const Eigen::Vector3d b = S.mean_y() - Q * S.mean_x();
      double e = 0.0;
      for (std::size_t k = 0; k < X.size(); ++k) e += (Q * X[k] + b - Y[k]).squaredNorm();
      return e;
    };
    const double best = sse(m.R);
    for (int axis = 0; axis < 3; ++axis)
      for (double a : {-1e-4, 1e-4}) {
        const Eigen::Matrix3d Q = rotation(a, Eigen::Vector3d::Unit(axis)) * m.R;
        CHECK(sse(Q) >= best - 1e-12 * (1.0 + best));
      }
  }
}

TEST_CASE("Horn's rotation of a half turn is found", "[horn]") {
  std::vector<Eigen::Vector3d> X = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {-1, 2, 0.5}};
  const Eigen::Matrix3d R = rotation(M_PI, Eigen::Vector3d(0, 0, 1));
  const Motion m = fit_rigid(sums(X, R, Eigen::Vector3d::Zero()));
  CHECK((m.R - R).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("Degenerate sets give a valid transform, never NaN", "[horn]") {
  SECTION("no point") {
    const Motion m = fit_rigid(FitSums{});
    CHECK(valid_rotation(m.R));
    CHECK(m.b.allFinite());
  }
  SECTION("one point: identity rotation, exact translation") {
    FitSums S;
    S.add({1, 2, 3}, {4, 6, 8});
    const Motion m = fit_rigid(S);
    CHECK(valid_rotation(m.R));
    CHECK((m.apply({1, 2, 3}) - Eigen::Vector3d(4, 6, 8)).norm() < 1e-12);
  }
  SECTION("two points: the segment is mapped exactly") {
    const Eigen::Matrix3d R = rotation(1.0, Eigen::Vector3d(1, 2, 3));
    const Eigen::Vector3d t(0.5, -1, 2);
    std::vector<Eigen::Vector3d> X = {{0, 0, 0}, {1, 0, 0}};
    const Motion m = fit_rigid(sums(X, R, t));
    CHECK(valid_rotation(m.R));
    for (const auto& x : X) CHECK((m.apply(x) - (R * x + t)).norm() < 1e-9);
  }
  SECTION("collinear points: mapped exactly with a valid rotation") {
    const Eigen::Matrix3d R = rotation(0.7, Eigen::Vector3d(0, 1, 1));
    const Eigen::Vector3d t(1, 1, 1);
    std::vector<Eigen::Vector3d> X;
    for (int k = 0; k < 6; ++k) X.emplace_back(k * 0.5, k * 0.25, -k * 0.1);
    const Motion m = fit_rigid(sums(X, R, t));
    CHECK(valid_rotation(m.R));
    for (const auto& x : X) CHECK((m.apply(x) - (R * x + t)).norm() < 1e-9);
  }
  SECTION("all points equal") {
    FitSums S;
    for (int k = 0; k < 4; ++k) S.add({1, 1, 1}, {2, 2, 2});
    const Motion m = fit_rigid(S);
    CHECK(valid_rotation(m.R));
    CHECK((m.apply({1, 1, 1}) - Eigen::Vector3d(2, 2, 2)).norm() < 1e-12);
  }
}

TEST_CASE("Sums add up: the fit of a union is the fit of the summed sums", "[horn]") {
  const Eigen::Matrix3d R = rotation(0.3, Eigen::Vector3d(1, 0, 0));
  const Eigen::Vector3d t(1, 2, 3);
  std::vector<Eigen::Vector3d> A = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, B = {{0, 0, 1}, {2, 2, 2}};
  FitSums all = sums(A, R, t);
  all += sums(B, R, t);
  std::vector<Eigen::Vector3d> AB = A;
  AB.insert(AB.end(), B.begin(), B.end());
  const FitSums direct = sums(AB, R, t);
  CHECK((fit_rigid(all).R - fit_rigid(direct).R).norm() < 1e-12);
  CHECK(fit_rigid(all).sse(all) < 1e-18 + 1e-12);
}

TEST_CASE("The stretch fit recovers a uniaxial stretch with rotation", "[stretch]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> X(200);
  for (auto& x : X) x = Eigen::Vector3d(u(rng) * 2, u(rng), u(rng) * 0.5);
  const Eigen::Vector3d a = Eigen::Vector3d(1, 0.2, 0).normalized();
  const double s = 1.3;
  const Eigen::Matrix3d R = rotation(0.4, Eigen::Vector3d(0, 0, 1));
  const Eigen::Matrix3d L = R * (Eigen::Matrix3d::Identity() + (s - 1) * a * a.transpose());
  const Eigen::Vector3d t(0.1, 0.2, -0.3);
  const Motion m = fit_stretch(sums(X, L, t));
  CHECK(std::abs(m.s - s) < 1e-6);
  CHECK(std::abs(std::abs(m.a.dot(a)) - 1.0) < 1e-6);
  CHECK((m.R - R).cwiseAbs().maxCoeff() < 1e-6);
  for (const auto& x : X) CHECK((m.apply(x) - (L * x + t)).norm() < 1e-6);
}

TEST_CASE("The stretch fit of a rigid motion has s = 1", "[stretch]") {
  std::vector<Eigen::Vector3d> X;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) X.emplace_back(i, j, (i * j) % 3);
  const Eigen::Matrix3d R = rotation(1.1, Eigen::Vector3d(1, 1, 0));
  const Motion m = fit_stretch(sums(X, R, Eigen::Vector3d(1, 0, 0)));
  CHECK(std::abs(m.s - 1.0) < 1e-6);
  CHECK(m.L.allFinite());
}
