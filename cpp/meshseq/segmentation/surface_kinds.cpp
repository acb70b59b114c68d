#include "meshseq/segmentation/surface_kinds.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "meshseq/fit/centred_points.h"
#include "meshseq/fit/fit_sums.h"
#include "meshseq/fit/horn.h"
#include "meshseq/fit/stretch_fit.h"
#include "meshseq/fit/surface_fit.h"
#include "meshseq/matching/projection.h"

namespace meshseq {

std::vector<int> SurfaceKinds::spread_frames(int frames) {
  std::vector<int> out;
  const int m = std::min(frames, kMaxFrames);
  for (int i = 1; i <= m; ++i) out.push_back(static_cast<int>(std::lround(static_cast<double>(i) * frames / m)));
  return out;
}

std::vector<int> SurfaceKinds::sample_of(const std::vector<int>& members, std::size_t most) {
  std::vector<int> out;
  const std::size_t step = (members.size() + most - 1) / most;
  for (std::size_t i = 0; i < members.size(); i += step) out.push_back(members[i]);
  return out;
}

SurfaceKinds::SurfaceKinds(const std::vector<int>& labels, const std::map<int, ClusterKind>& kind_of,
                           const std::vector<Eigen::Vector3d>& X0, double t_transf, int frames)
    : vertices_(X0.size()), t_transf_(t_transf) {
  if (labels.size() != X0.size()) throw std::invalid_argument("SurfaceKinds: one label per frame-0 vertex");
  std::map<int, std::vector<int>> members;
  for (std::size_t v = 0; v < labels.size(); ++v) {
    const auto k = kind_of.find(labels[v]);
    if (k != kind_of.end() && k->second == ClusterKind::rigid) members[labels[v]].push_back(static_cast<int>(v));
  }
  for (const auto& [id, m] : members) {
    Tally& t = tally_[id];
    t.sample = sample_of(m);
    for (int v : t.sample) t.at_rest.push_back(X0[v]);
    t.centre = centroid(t.at_rest);
  }
  if (!tally_.empty()) frames_ = spread_frames(frames);
}

void SurfaceKinds::add_frame(const std::vector<Eigen::Vector3d>& Xf, const TriangleMesh& mesh) {
  if (Xf.size() != vertices_) throw std::invalid_argument("SurfaceKinds: one position per frame-0 vertex");
  if (tally_.empty()) return;
  ++added_;
  const SurfaceQueries surface(mesh);
  for (auto& [id, t] : tally_) {
    const std::vector<Eigen::Vector3d>& X = t.at_rest;
    FitSums S;  // frame 0 -> the tracked positions, about the sample's centroid
    for (std::size_t k = 0; k < X.size(); ++k) S.add(X[k] - t.centre, Xf[t.sample[k]] - t.centre);
    const SurfaceFit rigid = fit_onto_surface(X, fit_rigid(S).uncentred(t.centre), surface, MotionKind::rigid);

    // The stretch from the tracked positions' stretch, and from the rigid fit on the surface
    // (s = 1, the tracked axis): the better of the two, so that it never fits worse than the
    // rigid motion it contains.
    const SurfaceFit stretch = fit_stretch_onto_surface(X, fit_stretch(S).uncentred(t.centre), rigid.motion, surface);
    // Where the frame-0 vertices lie, against the better of the two fits: still when never 4 x
    // further.
    const ClosestPoints near = surface.closest(X, {}, 1);
    double rest = 0.0;
    for (std::size_t k = 0; k < X.size(); ++k) rest += (X[k] - near.points[k]).squaredNorm();
    rest /= static_cast<double>(std::max<std::size_t>(X.size(), 1));
    const double fitted = std::min(rigid.mse, stretch.mse);
    if (rest > 4.0 * fitted) t.moves = true;
    if (fitted > 0.0) t.still = std::max(t.still, rest / fitted);
    // What the stretch adds to a rigid motion: the RMS of (s - 1) (x - c) . a.
    const double s = stretch.motion.s;
    double sum = 0.0;
    for (const auto& x : X) sum += std::pow((s - 1.0) * (x - t.centre).dot(stretch.motion.a), 2);
    const double moved = std::sqrt(sum / static_cast<double>(X.size()));
    // A frame the stretch explains by shrinking the cluster, by more than t_transf, is a
    // collapse onto the surface.
    if (stretch.mse <= 0.25 * rigid.mse && s < 1.0 && moved > t_transf_) t.collapsed = true;
    t.rigid += rigid.mse;
    t.stretch += stretch.mse;
    if (std::abs(s - 1.0) > std::abs(t.s - 1.0)) {
      t.s = s;
      t.moved = moved;
    }
  }
}

std::vector<KindChange> SurfaceKinds::changes() const {
  std::vector<KindChange> out;
  for (const auto& [id, t] : tally_)
    if (!t.moves && added_ > 0)
      out.push_back(KindChange{id, ClusterKind::static_, t.still, "surfaces"});
    else if (!t.collapsed && t.rigid > 0.0 && t.stretch <= 0.25 * t.rigid && t.s > 1.0 && t.moved > t_transf_)
      out.push_back(KindChange{id, ClusterKind::stretched, t.stretch / t.rigid, "surfaces"});
  return out;
}

}  // namespace meshseq
