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

// An affine map y = L x + b in input coordinates, as the fitted step motions of a cluster
// compose over the steps (SequenceMerge, SequenceDates).
struct Affine {
  Eigen::Matrix3d L = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();

  // w after this one: w o this.
  Affine then(const Motion& w) const { return Affine{w.L * L, w.L * b + w.b}; }
  // this one after w: this o w.
  Affine after(const Motion& w) const { return Affine{L * w.L, L * w.b + b}; }
};

// The difference of two affine maps on points taken relative to `centre`: (A - B)(x) =
// dL (x - centre) + dL centre + (bA - bB), as a Motion whose sse over sums with y = 0 is the
// summed squared norm of the difference.
inline Motion centred_difference(const Affine& a, const Affine& b, const Eigen::Vector3d& centre) {
  Motion d;
  d.L = a.L - b.L;
  d.b = d.L * centre + a.b - b.b;
  return d;
}

}  // namespace meshseq
