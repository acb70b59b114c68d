// fit_rigid: Horn's closed-form absolute orientation (Horn 1987, unit quaternions).
//
// Input   S  FitSums of the pairs (x_k -> y_k)
// Output  the rigid motion y = R x + t minimising sum |R x_k + t - y_k|^2.
// Degenerate sets (no pair, one pair, two pairs, collinear points) still give a valid
// rotation (orthonormal, det +1) and a finite translation: R = I for fewer than two
// pairs; otherwise one of the optimal rotations (the eigen-solver always returns a unit
// quaternion). Never NaN for finite input.
#pragma once
#include "meshseq/fit/fit_sums.h"
#include "meshseq/fit/motion.h"

namespace meshseq {

Motion fit_rigid(const FitSums& S);

// Rotation closest to the cross-covariance C = sum (y - my)(x - mx)^T (the heart of
// fit_rigid, reused by the stretch fit).
Eigen::Matrix3d horn_rotation(const Eigen::Matrix3d& C);

}  // namespace meshseq
