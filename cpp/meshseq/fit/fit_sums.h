// FitSums: additive sums over point pairs (x -> y) from which rigid (Horn) and
// uniaxial-stretch fits are computed in O(1).
//
// Because the sums add up, the fit of a union of clusters is the fit of the sum of
// their FitSums (method-notes, "Horn ... cross-covariance sums add up").
// Coordinates should be expressed relative to a common reference point (the
// segmenter uses frame 0's centroid) so that the centred moments keep their precision.
#pragma once
#include <Eigen/Dense>

namespace meshseq {

struct FitSums {
  double n = 0.0;                                   // number of pairs
  Eigen::Vector3d sx = Eigen::Vector3d::Zero();     // sum of x
  Eigen::Vector3d sy = Eigen::Vector3d::Zero();     // sum of y
  Eigen::Matrix3d sxx = Eigen::Matrix3d::Zero();    // sum of x x^T
  Eigen::Matrix3d syx = Eigen::Matrix3d::Zero();    // sum of y x^T
  double syy = 0.0;                                 // sum of |y|^2

  void add(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
    n += 1.0;
    sx += x;
    sy += y;
    sxx.noalias() += x * x.transpose();
    syx.noalias() += y * x.transpose();
    syy += y.squaredNorm();
  }
  // add() in two halves, for pairs whose x stay while their y change (the same x over many
  // frames): the x half once, then the y half each time, into a copy. Each sum gets the same
  // additions in the same order as add() gives it, so the result is add()'s to the last bit.
  void add_x(const Eigen::Vector3d& x) {
    n += 1.0;
    sx += x;
    sxx.noalias() += x * x.transpose();
  }
  void add_y(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
    sy += y;
    syx.noalias() += y * x.transpose();
    syy += y.squaredNorm();
  }
  FitSums& operator+=(const FitSums& o) {
    n += o.n; sx += o.sx; sy += o.sy; sxx += o.sxx; syx += o.syx; syy += o.syy;
    return *this;
  }
  friend FitSums operator+(FitSums a, const FitSums& b) { return a += b; }

  Eigen::Vector3d mean_x() const { return n > 0 ? Eigen::Vector3d(sx / n) : Eigen::Vector3d::Zero(); }
  Eigen::Vector3d mean_y() const { return n > 0 ? Eigen::Vector3d(sy / n) : Eigen::Vector3d::Zero(); }
  // Centred sums: sum (x - mx)(x - mx)^T and sum (y - my)(x - mx)^T.
  Eigen::Matrix3d cxx() const { return n > 0 ? Eigen::Matrix3d(sxx - sx * sx.transpose() / n) : Eigen::Matrix3d::Zero(); }
  Eigen::Matrix3d cyx() const { return n > 0 ? Eigen::Matrix3d(syx - sy * sx.transpose() / n) : Eigen::Matrix3d::Zero(); }
};

// The sums over the points x of S with the y side empty, so that Motion::sse gives the sum of
// |L x + b|^2 over them (the squared norm of a motion, or of a difference of two, on the points).
inline FitSums x_only(const FitSums& S) {
  FitSums o;
  o.n = S.n;
  o.sx = S.sx;
  o.sxx = S.sxx;
  return o;
}

}  // namespace meshseq
