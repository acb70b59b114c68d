// Residuals of a motion over a set of pairs, and the error types of the paper (4.3).
//
// ErrorType   average (AE: mean residual), max (ME: largest residual),
//             difference (DE = ME - AE, the spread; the paper's AE - ME is never
//             positive, see docs/method.md).
// residual_stats(m, idx, X, Y)   over the pairs (X[k] -> Y[k]) for k in idx:
//             mean and max of |m(X[k]) - Y[k]|.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "meshseq/fit/motion.h"

namespace meshseq {

enum class ErrorType { average, max, difference };

ErrorType parse_error_type(const std::string& name);  // throws std::invalid_argument
std::string to_string(ErrorType e);

struct ResidualStats {
  double mean = 0.0;
  double max = 0.0;
  double error(ErrorType e) const {
    switch (e) {
      case ErrorType::average: return mean;
      case ErrorType::max: return max;
      case ErrorType::difference: return max - mean;
    }
    return max;
  }
};

using Points = std::vector<Eigen::Vector3d>;

template <class Indices>
ResidualStats residual_stats(const Motion& m, const Indices& idx, const Points& X, const Points& Y) {
  ResidualStats r;
  std::size_t count = 0;
  for (auto k : idx) {
    const double d = (m.apply(X[k]) - Y[k]).norm();
    r.mean += d;
    if (d > r.max) r.max = d;
    ++count;
  }
  if (count) r.mean /= static_cast<double>(count);
  return r;
}

}  // namespace meshseq
