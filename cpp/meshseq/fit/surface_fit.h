// fit_onto_surface: the rigid motion or uniaxial stretch that brings points closest to a surface.
//
// Input   X        the points (a cluster's frame-0 vertices, or a sample of them)
//         start    the motion to start from (kind rigid or stretch; e.g. the fit of X onto
//                  tracked positions), y = L x + b
//         surface  SurfaceQueries over the target frame's triangles
//         kind     MotionKind::rigid: y = R (x - c) + c + t; MotionKind::stretch:
//                  y = R (I + (s-1) a a^T)(x - c) + c + t (c the centroid of X)
// Output  SurfaceFit: the motion (kind, R, s, a, L, b as Motion holds them), the distance from
//         each moved point to the surface and their mean square.
// Method  Levenberg-Marquardt on the point-to-plane distances n_k . (y_k - q_k), q_k the closest
//         point of the surface to y_k and n_k its triangle's normal, queried again at every
//         trial step (a step is taken only when it lowers them). The rotation is updated as
//         R(w) R0, the axis as a0 + u1 e1 + u2 e2 normalised (e1, e2 across a0), so every
//         parameter starts at 0; the translation's derivative is exact (n_k), the others are
//         forward differences. At most `iterations` accepted steps. Unlike a fit onto
//         corresponding points, a distance to the surface does not see a slide along it, and a
//         stretch with s near 0 flattens the points onto a plane, which any smooth surface
//         lies near (docs/method.md, "Kinds over the whole sequence").
#pragma once
#include <vector>

#include <Eigen/Dense>

#include "meshseq/fit/motion.h"
#include "meshseq/matching/projection.h"

namespace meshseq {

struct SurfaceFit {
  Motion motion;
  double mse = 0.0;               // mean squared distance to the surface
  std::vector<double> distances;  // from each moved point to the surface (empty when not finite)
};

SurfaceFit fit_onto_surface(const std::vector<Eigen::Vector3d>& X, const Motion& start, const SurfaceQueries& surface,
                            MotionKind kind, int iterations = 15);

// The uniaxial stretch onto the surface from two starts, the better kept, so that it never fits
// worse than the rigid motion it contains: `tracked` (a stretch, e.g. fitted to the tracked
// positions) and `rigid` (a rigid motion fitted onto the surface) with tracked's axis and s = 1.
SurfaceFit fit_stretch_onto_surface(const std::vector<Eigen::Vector3d>& X, const Motion& tracked, const Motion& rigid,
                                    const SurfaceQueries& surface);

}  // namespace meshseq
