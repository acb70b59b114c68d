#include "meshseq/fit/horn.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace meshseq {

namespace {
// The unit eigenvector of the largest eigenvalue of the symmetric N, or false when it is not
// well separated (the caller then solves the full problem). The eigenvalue is the largest root
// of the characteristic polynomial (coefficients from the power sums of N, Newton's method
// started above every root at the Gershgorin bound, so that it descends to the largest one);
// the eigenvector is orthogonal to the rows of N - lambda I, the 4-D cross product of three of
// them, the three that give the longest. Theobald's QCP does the same for RMSD (Acta Cryst. A
// 61, 2005); about ten times faster than the iterative solver on a 4 x 4.
bool largest_eigenvector(const Eigen::Matrix4d& N, Eigen::Vector4d& q) {
  const Eigen::Matrix4d N2 = N * N;
  const double p1 = N.trace(), p2 = N2.trace(), p3 = (N2 * N).trace(), p4 = (N2 * N2).trace();
  const double e1 = p1, e2 = (e1 * p1 - p2) / 2.0, e3 = (e2 * p1 - e1 * p2 + p3) / 3.0,
               e4 = (e3 * p1 - e2 * p2 + e1 * p3 - p4) / 4.0;
  double lambda = 0.0, scale = 0.0;
  for (int i = 0; i < 4; ++i) {
    lambda = std::max(lambda, N(i, i) + N.row(i).cwiseAbs().sum() - std::abs(N(i, i)));
    scale = std::max(scale, N.row(i).cwiseAbs().maxCoeff());
  }
  if (!(scale > 0.0)) return false;
  for (int it = 0; it < 100; ++it) {  // p(l) = l^4 - e1 l^3 + e2 l^2 - e3 l + e4
    const double l = lambda;
    const double p = (((l - e1) * l + e2) * l - e3) * l + e4;
    const double dp = ((4.0 * l - 3.0 * e1) * l + 2.0 * e2) * l - e3;
    if (!(dp > 0.0)) break;
    const double step = p / dp;
    lambda -= step;
    if (std::abs(step) <= 1e-15 * scale) break;
  }
  const Eigen::Matrix4d B = N - lambda * Eigen::Matrix4d::Identity();
  double best = 0.0;
  for (int skip = 0; skip < 4; ++skip) {
    Eigen::Matrix<double, 3, 4> R;
    for (int i = 0, r = 0; i < 4; ++i)
      if (i != skip) R.row(r++) = B.row(i);
    Eigen::Vector4d v;
    for (int j = 0; j < 4; ++j) {  // cofactor expansion along a fourth row e_j
      Eigen::Matrix3d minor;
      for (int c = 0, mc = 0; c < 4; ++c)
        if (c != j) minor.col(mc++) = R.col(c);
      v(j) = (j % 2 ? -1.0 : 1.0) * minor.determinant();
    }
    const double norm = v.norm();
    if (norm > best) {
      best = norm;
      q = v / norm;
    }
  }
  // Separated: the three rows span a 3-D space by a margin well above rounding (relative to
  // the scale cubed, the size of a 3 x 3 minor of N).
  return best > 1e-3 * scale * scale * scale && q.allFinite();
}
}  // namespace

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
  Eigen::Vector4d q;
  if (!largest_eigenvector(N, q)) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(N);
    q = es.eigenvectors().col(3);  // largest eigenvalue
  }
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
