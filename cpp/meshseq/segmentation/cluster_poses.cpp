#include "meshseq/segmentation/cluster_poses.h"

#include <algorithm>
#include <stdexcept>

#include "meshseq/matching/projection.h"
#include "meshseq/parallel.h"
#include "meshseq/remapping/remap.h"

namespace meshseq {

ClusterPoses::ClusterPoses(const std::vector<int>& labels, const std::map<int, ClusterKind>& kind_of,
                           const std::vector<Eigen::Vector3d>& X0)
    : labels_(labels), X0_(X0) {
  if (labels.size() != X0.size()) throw std::invalid_argument("ClusterPoses: one label per frame-0 vertex");
  std::map<int, std::vector<int>> members;
  for (std::size_t v = 0; v < labels.size(); ++v) members[labels[v]].push_back(static_cast<int>(v));
  for (const auto& [id, m] : members) {
    const auto k = kind_of.find(id);
    clusters_.push_back(Cluster{id, k == kind_of.end() ? ClusterKind::rigid : k->second, ClusterSample(m, X0, kMaxPoints)});
  }
}

ClusterPoses::Frame ClusterPoses::at(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& Xf) const {
  return at(mesh, SurfaceQueries(mesh), Xf);
}

ClusterPoses::Frame ClusterPoses::at(const TriangleMesh& mesh, const SurfaceQueries& surface,
                                     const std::vector<Eigen::Vector3d>& Xf) const {
  if (Xf.size() != X0_.size()) throw std::invalid_argument("ClusterPoses: one position per frame-0 vertex");
  std::vector<Motion> motion(clusters_.size());
  auto fit_one = [&](const Cluster& c) {
    if (c.kind == ClusterKind::static_) return Motion{};
    const bool stretched = c.kind == ClusterKind::stretched;
    const auto fits = c.sample.fit_onto(surface, Xf, stretched);
    const SurfaceFit& f = stretched ? fits.stretch : fits.rigid;
    if (!f.distances.empty()) return f.motion;
    // Blown up: the fit to the tracked positions.
    return fit_motion(c.kind, c.sample.tracked_sums(Xf)).uncentred(c.sample.centre);
  };
  parallel_for(clusters_.size(), [&](std::size_t i) { motion[i] = fit_one(clusters_[i]); });

  Frame out;
  std::map<int, std::size_t> index;
  for (std::size_t i = 0; i < clusters_.size(); ++i) index[clusters_[i].id] = i;
  // Where the poses carry every vertex, and where the tracking alone labels the frame.
  std::vector<Eigen::Vector3d> P(X0_.size());
  for (std::size_t v = 0; v < X0_.size(); ++v) P[v] = motion[index.at(labels_[v])].apply(X0_[v]);
  const std::vector<int> posed = nearest_vertices(mesh.V, P);
  out.track = nearest_vertices(mesh.V, Xf);
  const std::vector<int> tracked_labels = remap_labels(mesh, out.track, labels_);
  std::map<int, std::size_t> agree, size;
  for (std::size_t v = 0; v < X0_.size(); ++v) {
    ++size[labels_[v]];
    agree[labels_[v]] += tracked_labels[posed[v]] == labels_[v];
  }
  for (std::size_t i = 0; i < clusters_.size(); ++i) {
    const int id = clusters_[i].id;
    Pose& p = out.pose[id];
    p.motion = motion[i];
    p.agreement = static_cast<double>(agree[id]) / static_cast<double>(std::max<std::size_t>(size[id], 1));
    p.kept = p.agreement >= kMinAgreement;
  }
  for (std::size_t v = 0; v < X0_.size(); ++v)
    if (out.pose.at(labels_[v]).kept) out.track[v] = posed[v];
  return out;
}

}  // namespace meshseq
