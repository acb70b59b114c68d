// ClusterSample: the points of a cluster that the tests on the frames' own surfaces fit
// (SurfaceKinds, SurfaceMisfit), and the fits they make of them onto a frame's surface.
//
// Construction  members (the cluster's frame-0 vertices, in index order), X0 (frame-0 positions),
//               most: every k-th member is kept, at most `most`. That spreads over the cluster
//               whether the mesh's vertex order runs along its surface (as a generated or
//               scanned grid's does) or is shuffled.
// fit_onto(surface, Xf, with_stretch)  Xf: the tracked positions at frame f of every frame-0
//               vertex. The rigid motion onto the surface, started from the rigid fit to the
//               tracked positions; with_stretch, also the uniaxial stretch, started from the
//               tracked stretch and from that rigid result, the better kept
//               (fit_stretch_onto_surface). The tracking only gives the starts.
// fit_stretch_onto(surface, tracked, rigid)  the stretch of fit_onto alone: tracked the sample's
//               tracked_sums, rigid its rigid fit onto the surface (for a caller that decides on
//               the rigid fit whether it needs the stretch).
// tracked_sums(Xf)  the fit sums from the sample's frame-0 points to their tracked positions Xf
//               (of every frame-0 vertex), both about the sample's centroid: the fits to the
//               tracked positions, which start those onto the surface.
// rest_distances(surface)  the distance from each sampled point, left where it is at frame 0,
//               to the surface.
#pragma once
#include <cstddef>
#include <vector>

#include <Eigen/Dense>

#include "meshseq/fit/fit_sums.h"
#include "meshseq/fit/surface_fit.h"
#include "meshseq/matching/projection.h"

namespace meshseq {

struct ClusterSample {
  ClusterSample(const std::vector<int>& members, const std::vector<Eigen::Vector3d>& X0, std::size_t most);

  struct OnSurface {
    SurfaceFit rigid, stretch;  // stretch: only when asked for
  };
  OnSurface fit_onto(const SurfaceQueries& surface, const std::vector<Eigen::Vector3d>& Xf, bool with_stretch) const;
  SurfaceFit fit_stretch_onto(const SurfaceQueries& surface, const FitSums& tracked, const SurfaceFit& rigid) const;
  FitSums tracked_sums(const std::vector<Eigen::Vector3d>& Xf) const;
  std::vector<double> rest_distances(const SurfaceQueries& surface) const;

  std::vector<int> members;              // the frame-0 vertices kept
  std::vector<Eigen::Vector3d> at_rest;  // their frame-0 positions
  Eigen::Vector3d centre;                // and the centroid of those
};

}  // namespace meshseq
