#include "meshseq/fit/horn.h"

#include <Eigen/Eigenvalues>

namespace meshseq {

Eigen::Matrix3d horn_rotation(const Eigen::Matrix3d& C) {
  // Horn's notation: M = sum x' y'^T with S_ab = sum x'_a y'_b, i.e. M = C^T.
  const Eigen::Matrix3d M = C.transpose();
  const double scale = M.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d S = M / scale;  // conditioning only; the eigenvectors are unchanged
  Eigen::Matrix4d N;
  N << S(0, 0) + S(1, 1) + S(2, 2), S(1, 2) - S(2, 1), S(2, 0) - S(0, 2), S(0, 1) - S(1, 0),
      S(1, 2) - S(2, 1), S(0, 0) - S(1, 1) - S(2, 2), S(0, 1) + S(1, 0), S(2, 0) + S(0, 2),
      S(2, 0) - S(0, 2), S(0, 1) + S(1, 0), -S(0, 0) + S(1, 1) - S(2, 2), S(1, 2) + S(2, 1),
      S(0, 1) - S(1, 0), S(2, 0) + S(0, 2), S(1, 2) + S(2, 1), -S(0, 0) - S(1, 1) + S(2, 2);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(N);
  Eigen::Vector4d q = es.eigenvectors().col(3);  // largest eigenvalue
  const double qn = q.norm();
  if (!(qn > 0.0) || !q.allFinite()) return Eigen::Matrix3d::Identity();
  q /= qn;
  const Eigen::Quaterniond quat(q(0), q(1), q(2), q(3));
  return quat.toRotationMatrix();
}

Motion fit_rigid(const FitSums& S) {
  Motion m;
  m.kind = MotionKind::rigid;
  if (S.n <= 0.0) return m;
  const Eigen::Vector3d mx = S.mean_x(), my = S.mean_y();
  m.R = S.n >= 2.0 ? horn_rotation(S.cyx()) : Eigen::Matrix3d::Identity();
  m.L = m.R;
  m.b = my - m.R * mx;
  return m;
}

}  // namespace meshseq
