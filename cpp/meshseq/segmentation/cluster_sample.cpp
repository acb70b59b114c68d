#include "meshseq/segmentation/cluster_sample.h"

#include "meshseq/fit/centred_points.h"
#include "meshseq/fit/fit_sums.h"
#include "meshseq/fit/horn.h"
#include "meshseq/fit/stretch_fit.h"

namespace meshseq {

ClusterSample::ClusterSample(const std::vector<int>& all, const std::vector<Eigen::Vector3d>& X0, std::size_t most) {
  const std::size_t step = (all.size() + most - 1) / most;
  for (std::size_t i = 0; i < all.size(); i += step) {
    members.push_back(all[i]);
    at_rest.push_back(X0[all[i]]);
  }
  centre = centroid(at_rest);
}

ClusterSample::OnSurface ClusterSample::fit_onto(const SurfaceQueries& surface, const std::vector<Eigen::Vector3d>& Xf,
                                                 bool with_stretch) const {
  const FitSums S = tracked_sums(Xf);
  OnSurface out;
  out.rigid = fit_onto_surface(at_rest, fit_rigid(S).uncentred(centre), surface, MotionKind::rigid);
  if (with_stretch) out.stretch = fit_stretch_onto(surface, S, out.rigid);
  return out;
}

SurfaceFit ClusterSample::fit_stretch_onto(const SurfaceQueries& surface, const FitSums& tracked,
                                           const SurfaceFit& rigid) const {
  return fit_stretch_onto_surface(at_rest, fit_stretch(tracked).uncentred(centre), rigid.motion, surface);
}

FitSums ClusterSample::tracked_sums(const std::vector<Eigen::Vector3d>& Xf) const {
  FitSums S;
  for (std::size_t k = 0; k < at_rest.size(); ++k) S.add(at_rest[k] - centre, Xf[members[k]] - centre);
  return S;
}

std::vector<double> ClusterSample::rest_distances(const SurfaceQueries& surface) const {
  const ClosestPoints near = surface.closest(at_rest, {}, 1);
  std::vector<double> d(at_rest.size());
  for (std::size_t k = 0; k < d.size(); ++k) d[k] = (at_rest[k] - near.points[k]).norm();
  return d;
}

}  // namespace meshseq
