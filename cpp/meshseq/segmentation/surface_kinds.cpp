#include "meshseq/segmentation/surface_kinds.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "meshseq/matching/projection.h"
#include "meshseq/parallel.h"

namespace meshseq {

namespace {
// The median of the squares of d (0 when empty).
double median_square(std::vector<double> d) {
  if (d.empty()) return 0.0;
  const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return *mid * *mid;
}
}  // namespace

std::vector<int> SurfaceKinds::spread_frames(int frames) {
  std::vector<int> out;
  const int m = std::min(frames, kMaxFrames);
  for (int i = 1; i <= m; ++i) out.push_back(static_cast<int>(std::lround(static_cast<double>(i) * frames / m)));
  return out;
}

SurfaceKinds::SurfaceKinds(const std::vector<int>& labels, const std::map<int, ClusterKind>& kind_of,
                           const std::vector<Eigen::Vector3d>& X0, double t_transf, int frames, bool still_only)
    : vertices_(X0.size()), t_transf_(t_transf), still_only_(still_only) {
  if (labels.size() != X0.size()) throw std::invalid_argument("SurfaceKinds: one label per frame-0 vertex");
  std::map<int, std::vector<int>> members;
  for (std::size_t v = 0; v < labels.size(); ++v) {
    const auto k = kind_of.find(labels[v]);
    if (k != kind_of.end() && k->second != ClusterKind::static_) members[labels[v]].push_back(static_cast<int>(v));
  }
  for (const auto& [id, m] : members) tally_.emplace(id, Tally{ClusterSample(m, X0, kMaxPoints), kind_of.at(id)});
  if (!tally_.empty()) frames_ = spread_frames(frames);
}

void SurfaceKinds::add_frame(const std::vector<Eigen::Vector3d>& Xf, const TriangleMesh& mesh) {
  if (Xf.size() != vertices_) throw std::invalid_argument("SurfaceKinds: one position per frame-0 vertex");
  if (tally_.empty()) return;
  ++added_;
  const SurfaceQueries surface(mesh);
  std::vector<Tally*> work;
  for (auto& [id, t] : tally_)
    if (!(still_only_ && t.moves)) work.push_back(&t);  // a cluster seen moving once moves
  parallel_for(work.size(), [&](std::size_t i) { add(*work[i], surface, Xf); });
}

void SurfaceKinds::add(Tally& t, const SurfaceQueries& surface, const std::vector<Eigen::Vector3d>& Xf) const {
  const std::vector<Eigen::Vector3d>& X = t.sample.at_rest;
  const Eigen::Vector3d& centre = t.sample.centre;
  const SurfaceFit rigid = t.sample.fit_onto(surface, Xf, false).rigid;
  // Where the frame-0 vertices lie, against the better of the two fits, on the typical point
  // (the median squared distance): still when never 4 x further.
  const double rest = median_square(t.sample.rest_distances(surface));
  const double by_rigid = rigid.distances.empty() ? rest : median_square(rigid.distances);
  if (still_only_ && rest > 4.0 * by_rigid) {  // moves: the stretch could only fit closer
    t.moves = true;
    return;
  }
  const SurfaceFit stretch = t.sample.fit_stretch_onto(surface, t.sample.tracked_sums(Xf), rigid);
  const double fitted = std::min(by_rigid, stretch.distances.empty() ? rest : median_square(stretch.distances));
  const bool moved_here = rest > 4.0 * fitted;
  if (moved_here) t.moves = true;
  if (fitted > 0.0) t.still = std::max(t.still, rest / fitted);
  // The kind is read at the frames where the cluster has moved: at the others both fits lie on
  // the noise alike, and their sums would only pull the ratio towards 1.
  if (!moved_here) return;
  // What the stretch adds to a rigid motion: the RMS of (s - 1) (x - c) . a.
  const double s = stretch.motion.s;
  double sum = 0.0;
  for (const auto& x : X) sum += std::pow((s - 1.0) * (x - centre).dot(stretch.motion.a), 2);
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

std::vector<KindChange> SurfaceKinds::changes() const {
  std::vector<KindChange> out;
  if (added_ == 0) return out;
  for (const auto& [id, t] : tally_) {
    const double ratio = t.rigid > 0.0 ? t.stretch / t.rigid : 1.0;
    const bool stretched = !t.collapsed && t.rigid > 0.0 && ratio <= 0.25 && t.s > 1.0 && t.moved > t_transf_;
    if (!t.moves)
      out.push_back(KindChange{id, ClusterKind::static_, t.still, "surfaces"});
    else if (still_only_)
      continue;
    else if (stretched && t.was == ClusterKind::rigid)
      out.push_back(KindChange{id, ClusterKind::stretched, ratio, "surfaces"});
    else if (t.was == ClusterKind::stretched && ratio > kRigidOnSurfaces)
      out.push_back(KindChange{id, ClusterKind::rigid, ratio, "surfaces"});
  }
  return out;
}

}  // namespace meshseq
