#include "meshseq/segmentation/sequence_kinds.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace meshseq {

SequenceKinds::SequenceKinds(std::vector<int> labels, const std::map<int, ClusterKind>& kind_of,
                             const std::vector<Eigen::Vector3d>& X0, double t_transf, double t_static,
                             const Adjacency* adj, bool still_only)
    : labels_(std::move(labels)), frame0_(X0), t_transf_(t_transf), t_static_(t_static), still_only_(still_only) {
  if (labels_.size() != X0.size()) throw std::invalid_argument("SequenceKinds: one label per frame-0 vertex");
  if (adj && adj->size() != labels_.size()) throw std::invalid_argument("SequenceKinds: one adjacency row per vertex");
  for (std::size_t v = 0; v < labels_.size(); ++v) {
    const auto k = kind_of.find(labels_[v]);
    const bool tested = k == kind_of.end() || k->second == ClusterKind::rigid ||
                        (still_only && k->second == ClusterKind::stretched);
    if (!tested) continue;
    Tally& t = tally_[labels_[v]];
    t.n += 1.0;
    t.at_rest.add(frame0_.points[v], Eigen::Vector3d::Zero());
  }
  if (!adj) return;
  // Each vertex's rings within its cluster, breadth first.
  around_.resize(labels_.size());
  std::vector<int> seen(labels_.size(), -1);
  for (std::size_t v = 0; v < labels_.size(); ++v) {
    if (!tally_.count(labels_[v])) continue;
    std::vector<int>& ring = around_[v];
    ring.push_back(static_cast<int>(v));
    seen[v] = static_cast<int>(v);
    for (std::size_t from = 0, r = 0; r < static_cast<std::size_t>(kSmoothRings); ++r) {
      const std::size_t to = ring.size();
      for (std::size_t i = from; i < to; ++i)
        for (int u : adj->neighbours(ring[i]))
          if (seen[u] != static_cast<int>(v) && labels_[u] == labels_[v]) {
            seen[u] = static_cast<int>(v);
            ring.push_back(u);
          }
      from = to;
    }
  }
  frame0_averaged_.assign(labels_.size(), Eigen::Vector3d::Zero());
  for (std::size_t v = 0; v < labels_.size(); ++v)
    if (!around_[v].empty()) frame0_averaged_[v] = averaged(frame0_.points, v);
}

Eigen::Vector3d SequenceKinds::averaged(const std::vector<Eigen::Vector3d>& X, std::size_t v) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int u : around_[v]) sum += X[u];
  return sum / static_cast<double>(around_[v].size());
}

void SequenceKinds::add_frame(const std::vector<Eigen::Vector3d>& Xf) {
  if (Xf.size() != labels_.size()) throw std::invalid_argument("SequenceKinds: one position per frame-0 vertex");
  std::map<int, FitSums> sums, smooth;
  std::vector<Eigen::Vector3d> centred;
  if (!around_.empty()) {
    centred.resize(Xf.size());
    for (std::size_t v = 0; v < Xf.size(); ++v) centred[v] = frame0_(Xf[v]);
  }
  for (std::size_t v = 0; v < labels_.size(); ++v) {
    if (!tally_.count(labels_[v])) continue;
    sums[labels_[v]].add(frame0_.points[v], frame0_(Xf[v]));
    if (!around_.empty()) smooth[labels_[v]].add(frame0_averaged_[v], averaged(centred, v));
  }
  for (auto& [id, t] : tally_) {
    const FitSums& S = sums[id];
    if (S.n < 1.0) continue;
    const Motion m = fit_rigid(S);
    // How far the fit moves the cluster's frame-0 positions: |(L - I) x + b| over them.
    Motion shift = m;
    shift.L -= Eigen::Matrix3d::Identity();
    const double moved = std::sqrt(shift.sse(t.at_rest) / t.at_rest.n);
    t.moved = std::max(t.moved, moved);
    // The stretch test: on the averaged positions when there are (a registered sequence); at
    // the frames where the cluster has moved (by over t_static, when there is one): at the
    // others both fits lie on the noise alike, and summed in they would pull the ratio to 1.
    if (still_only_ || (t_static_ > 0.0 && !(moved > t_static_))) continue;
    const FitSums& T = around_.empty() ? S : smooth[id];
    const double r = fit_rigid(T).sse(T), s = fit_stretch(T).sse(T);
    t.rigid += r;
    t.stretch += s;
    t.rigid_off = t.rigid_off || std::sqrt(r / S.n) > t_transf_;
  }
  ++frames_;
}

std::vector<KindChange> SequenceKinds::changes() const {
  std::vector<KindChange> out;
  for (const auto& [id, t] : tally_) {
    if (frames_ > 0 && t.at_rest.n > 0.0 && t.moved < t_static_)
      out.push_back(KindChange{id, ClusterKind::static_, t.moved / t_static_});
    else if (!still_only_ && t.rigid_off && t.rigid > 0.0 && t.stretch <= 0.25 * t.rigid)
      out.push_back(KindChange{id, ClusterKind::stretched, t.stretch / t.rigid,
                               around_.empty() ? "positions" : "averaged positions"});
  }
  return out;
}

}  // namespace meshseq
