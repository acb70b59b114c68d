// Motion: the transform of one cluster over one frame step, y = L x + b.
//
// kind      identity (static), rigid (L = R) or stretch (L = R (I + (s-1) a a^T)).
// R, s, a   the rotation, the stretch factor and the unit stretch axis (s = 1 for rigid).
// L, b      the linear part and the offset actually applied.
#pragma once
#include <Eigen/Dense>

namespace meshseq {

enum class MotionKind { identity, rigid, stretch };

struct Motion {
  MotionKind kind = MotionKind::identity;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  double s = 1.0;
  Eigen::Vector3d a = Eigen::Vector3d::UnitX();
  Eigen::Matrix3d L = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return L * x + b; }
  // Sum of squared residuals |L x + b - y|^2 over the pairs of the sums, in O(1).
  template <class Sums>
  double sse(const Sums& S) const {
    const double v = (L.transpose() * L * S.sxx).trace() + S.n * b.squaredNorm() + S.syy +
                     2.0 * b.dot(L * S.sx) - 2.0 * (L * S.syx.transpose()).trace() -
                     2.0 * b.dot(S.sy);
    return v > 0.0 ? v : 0.0;
  }
  // The same motion in the un-centred frame: x' = x + c, y' = y + c.
  Motion uncentred(const Eigen::Vector3d& c) const {
    Motion m = *this;
    m.b = b + c - L * c;
    return m;
  }
};

}  // namespace meshseq
