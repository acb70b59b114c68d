#include "meshseq/fit/stretch_fit.h"

#include <Eigen/SVD>
#include <Eigen/Eigenvalues>

#include "meshseq/fit/horn.h"

namespace meshseq {

namespace {
Motion make(const Eigen::Matrix3d& R, double s, const Eigen::Vector3d& a,
            const Eigen::Vector3d& mx, const Eigen::Vector3d& my) {
  Motion m;
  m.kind = MotionKind::stretch;
  m.R = R;
  m.s = s;
  m.a = a;
  m.L = R * (Eigen::Matrix3d::Identity() + (s - 1.0) * a * a.transpose());
  m.b = my - m.L * mx;
  return m;
}
}  // namespace

Motion fit_stretch(const FitSums& S) {
  const Motion rigid = fit_rigid(S);
  const Eigen::Vector3d mx = S.mean_x(), my = S.mean_y();
  if (S.n < 4.0) return make(rigid.R, 1.0, Eigen::Vector3d::UnitX(), mx, my);
  const Eigen::Matrix3d C = S.cyx(), Cxx = S.cxx();
  const double lambda = 1e-6 * Cxx.trace() + 1e-300;
  const Eigen::Matrix3d A =
      (C + lambda * rigid.R) * (Cxx + lambda * Eigen::Matrix3d::Identity()).inverse();
  if (!A.allFinite()) return make(rigid.R, 1.0, Eigen::Vector3d::UnitX(), mx, my);

  // Polar decomposition A = R P via the SVD, keeping det R = +1.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  Eigen::Vector3d sig = svd.singularValues();
  if ((U * V.transpose()).determinant() < 0.0) {
    U.col(2) *= -1.0;
    sig(2) *= -1.0;
  }
  const Eigen::Matrix3d P = V * sig.asDiagonal() * V.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (P + P.transpose()));
  int k = 0;
  for (int j = 1; j < 3; ++j)
    if (std::abs(es.eigenvalues()(j) - 1.0) > std::abs(es.eigenvalues()(k) - 1.0)) k = j;
  Eigen::Vector3d a = es.eigenvectors().col(k).normalized();
  double s = es.eigenvalues()(k);
  Eigen::Matrix3d R = U * V.transpose();

  const double axx = a.dot(Cxx * a);
  for (int it = 0; it < 4 && axx > 0.0; ++it) {
    const Eigen::Matrix3d Pu = Eigen::Matrix3d::Identity() + (s - 1.0) * a * a.transpose();
    R = horn_rotation(C * Pu);
    s = a.dot(R.transpose() * C * a) / axx;
  }
  if (!(s > 0.0) || !std::isfinite(s)) return make(rigid.R, 1.0, a, mx, my);
  return make(R, s, a, mx, my);
}

}  // namespace meshseq
