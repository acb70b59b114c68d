#include "meshseq/fit/surface_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "meshseq/fit/centred_points.h"

namespace meshseq {
namespace {

// A step that lowers the mean squared distance by less than this fraction ends the fit: the
// kind test reads ratios of those distances to two digits.
constexpr double kSettled = 1e-4;

// The model of fit_onto_surface around its start (see the header): parameters
// w (0..2), t (3..5), and for a stretch log(s / s0) (6) and the axis offsets u (7, 8).
struct Model {
  Eigen::Vector3d c;
  Eigen::Matrix3d R0;
  double s0 = 1.0;
  Eigen::Vector3d a0, e1, e2;
  bool stretch = false;

  int size() const { return stretch ? 9 : 6; }

  Motion motion(const Eigen::VectorXd& p) const {
    Motion m;
    m.kind = stretch ? MotionKind::stretch : MotionKind::rigid;
    const Eigen::Vector3d w = p.head<3>();
    const double angle = w.norm();
    m.R = (angle > 0.0 ? Eigen::Matrix3d(Eigen::AngleAxisd(angle, w / angle)) : Eigen::Matrix3d::Identity()) * R0;
    m.L = m.R;
    if (stretch) {
      m.s = s0 * std::exp(p[6]);
      m.a = (a0 + p[7] * e1 + p[8] * e2).normalized();
      m.L = m.R * (Eigen::Matrix3d::Identity() + (m.s - 1.0) * m.a * m.a.transpose());
    }
    m.b = c + p.segment<3>(3) - m.L * c;
    return m;
  }
};

// The signed distance of d = y - q along the normal n of q's triangle; |d| on a degenerate
// triangle (zero normal).
double plane_distance(const Eigen::Vector3d& n, const Eigen::Vector3d& d) {
  return n.squaredNorm() > 0.0 ? n.dot(d) : d.norm();
}

struct Evaluation {
  std::vector<Eigen::Vector3d> Y;
  ClosestPoints near;
  Eigen::VectorXd r;  // point-to-plane distances
  double cost = std::numeric_limits<double>::infinity();
};

void move(const Motion& m, const std::vector<Eigen::Vector3d>& X, std::vector<Eigen::Vector3d>& Y) {
  Y.resize(X.size());
  for (std::size_t k = 0; k < X.size(); ++k) Y[k] = m.apply(X[k]);
}

Evaluation evaluate(const Motion& m, const std::vector<Eigen::Vector3d>& X, const SurfaceQueries& surface,
                    const std::vector<int>& hints) {
  Evaluation e;
  move(m, X, e.Y);
  for (const auto& y : e.Y)
    if (!y.allFinite()) return e;
  e.near = surface.closest(e.Y, hints, 1);
  e.r.resize(static_cast<Eigen::Index>(X.size()));
  double sum = 0.0;
  for (std::size_t k = 0; k < X.size(); ++k) {
    e.r[static_cast<Eigen::Index>(k)] = plane_distance(e.near.normals[k], e.Y[k] - e.near.points[k]);
    sum += e.r[static_cast<Eigen::Index>(k)] * e.r[static_cast<Eigen::Index>(k)];
  }
  e.cost = X.empty() ? 0.0 : sum / static_cast<double>(X.size());
  return e;
}

}  // namespace

SurfaceFit fit_onto_surface(const std::vector<Eigen::Vector3d>& X, const Motion& start, const SurfaceQueries& surface,
                            MotionKind kind, int iterations) {
  Model model;
  model.stretch = kind == MotionKind::stretch && X.size() >= 4;  // a stretch needs 4 points (fit_stretch)
  model.c = centroid(X);
  model.R0 = start.R;
  const Eigen::Matrix3d L0 = start.L;
  if (model.stretch) {
    model.s0 = start.kind == MotionKind::stretch && start.s > 1e-3 ? start.s : 1.0;
    model.a0 = start.a.squaredNorm() > 0.0 ? start.a.normalized() : Eigen::Vector3d::UnitX();
    model.e1 = model.a0.unitOrthogonal();
    model.e2 = model.a0.cross(model.e1);
    if (start.kind != MotionKind::stretch) model.R0 = start.L;  // a rigid start: L = R
  }
  Eigen::VectorXd p = Eigen::VectorXd::Zero(model.size());
  p.segment<3>(3) = L0 * model.c + start.b - model.c;  // y = L x + b = R S (x - c) + c + t

  Evaluation cur = evaluate(model.motion(p), X, surface, {});
  const auto n = static_cast<Eigen::Index>(X.size());
  if (std::isfinite(cur.cost) && n >= 3) {
    const double h = 1e-7;
    double damping = 1e-3;
    std::vector<Eigen::Vector3d> Yh;
    for (int it = 0; it < iterations; ++it) {
      Eigen::MatrixXd J(n, model.size());
      for (Eigen::Index k = 0; k < n; ++k) J.block<1, 3>(k, 3) = cur.near.normals[k].transpose();
      for (int j = 0; j < model.size(); ++j) {
        if (j >= 3 && j < 6) continue;
        Eigen::VectorXd q = p;
        q[j] += h;
        move(model.motion(q), X, Yh);
        for (Eigen::Index k = 0; k < n; ++k) {
          J(k, j) = (plane_distance(cur.near.normals[k], Yh[k] - cur.near.points[k]) - cur.r[k]) / h;
        }
      }
      const Eigen::MatrixXd A = J.transpose() * J;
      const Eigen::VectorXd g = J.transpose() * cur.r;
      // Levenberg-Marquardt: damp until a step lowers the distances (at most 6 tries).
      bool taken = false, settled = false;
      for (int tries = 0; tries < 6 && !taken; ++tries) {
        Eigen::MatrixXd D = A;
        D.diagonal() += damping * A.diagonal() + Eigen::VectorXd::Constant(model.size(), 1e-12);
        const Eigen::VectorXd step = D.ldlt().solve(-g);
        if (!step.allFinite()) break;
        const Eigen::VectorXd q = p + step;
        Evaluation trial = evaluate(model.motion(q), X, surface, cur.near.faces);
        if (trial.cost < cur.cost) {
          settled = cur.cost - trial.cost <= kSettled * cur.cost;
          p = q;
          cur = std::move(trial);
          damping = std::max(damping / 3.0, 1e-7);
          taken = true;
        } else {
          damping *= 4.0;
        }
      }
      if (!taken || settled) break;
    }
  }
  SurfaceFit out;
  out.motion = model.motion(p);
  if (!std::isfinite(cur.cost)) {
    out.mse = std::numeric_limits<double>::infinity();
    return out;
  }
  if (n == 0) return out;
  double sum = 0.0;
  out.distances.resize(X.size());
  for (Eigen::Index k = 0; k < n; ++k) {
    out.distances[k] = (cur.Y[k] - cur.near.points[k]).norm();
    sum += out.distances[k] * out.distances[k];
  }
  out.mse = sum / static_cast<double>(n);
  return out;
}

SurfaceFit fit_stretch_onto_surface(const std::vector<Eigen::Vector3d>& X, const Motion& tracked, const Motion& rigid,
                                    const SurfaceQueries& surface) {
  SurfaceFit best = fit_onto_surface(X, tracked, surface, MotionKind::stretch);
  Motion from_rigid = rigid;
  from_rigid.kind = MotionKind::stretch;
  from_rigid.a = tracked.a;
  from_rigid.s = 1.0;
  SurfaceFit other = fit_onto_surface(X, from_rigid, surface, MotionKind::stretch);
  return other.mse < best.mse ? other : best;
}

}  // namespace meshseq
