// CentredPoints: points expressed relative to their centroid, the common reference point that
// FitSums asks for (its centred moments keep their precision there).
//
// centroid(X)       the mean of X (zero for no point).
// CentredPoints c(X)  c.centre = centroid(X), c.points[k] = X[k] - c.centre; c(x) = x - c.centre
//                   expresses a point of any other frame in the same reference.
#pragma once
#include <vector>

#include <Eigen/Dense>

namespace meshseq {

inline Eigen::Vector3d centroid(const std::vector<Eigen::Vector3d>& X) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& x : X) c += x;
  return X.empty() ? c : Eigen::Vector3d(c / static_cast<double>(X.size()));
}

struct CentredPoints {
  explicit CentredPoints(const std::vector<Eigen::Vector3d>& X) : centre(centroid(X)) {
    points.reserve(X.size());
    for (const auto& x : X) points.push_back(x - centre);
  }
  Eigen::Vector3d operator()(const Eigen::Vector3d& x) const { return x - centre; }

  Eigen::Vector3d centre;
  std::vector<Eigen::Vector3d> points;
};

}  // namespace meshseq
