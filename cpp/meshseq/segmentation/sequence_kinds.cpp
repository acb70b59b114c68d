#include "meshseq/segmentation/sequence_kinds.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace meshseq {

SequenceKinds::SequenceKinds(std::vector<int> labels, const std::map<int, ClusterKind>& kind_of,
                             const std::vector<Eigen::Vector3d>& X0, double t_transf, double t_static)
    : labels_(std::move(labels)), frame0_(X0), t_transf_(t_transf), t_static_(t_static) {
  if (labels_.size() != X0.size()) throw std::invalid_argument("SequenceKinds: one label per frame-0 vertex");
  for (std::size_t v = 0; v < labels_.size(); ++v) {
    const auto k = kind_of.find(labels_[v]);
    if (k != kind_of.end() && k->second != ClusterKind::rigid) continue;
    Tally& t = tally_[labels_[v]];
    t.n += 1.0;
    t.at_rest.add(frame0_.points[v], Eigen::Vector3d::Zero());
  }
}

void SequenceKinds::add_frame(const std::vector<Eigen::Vector3d>& Xf) {
  if (Xf.size() != labels_.size()) throw std::invalid_argument("SequenceKinds: one position per frame-0 vertex");
  std::map<int, FitSums> sums;
  for (std::size_t v = 0; v < labels_.size(); ++v)
    if (tally_.count(labels_[v])) sums[labels_[v]].add(frame0_.points[v], frame0_(Xf[v]));
  for (auto& [id, t] : tally_) {
    const FitSums& S = sums[id];
    if (S.n < 1.0) continue;
    const Motion m = fit_rigid(S);
    const double r = m.sse(S), s = fit_stretch(S).sse(S);
    t.rigid += r;
    t.stretch += s;
    t.rigid_off = t.rigid_off || std::sqrt(r / S.n) > t_transf_;
    // How far the fit moves the cluster's frame-0 positions: |(L - I) x + b| over them.
    Motion shift = m;
    shift.L -= Eigen::Matrix3d::Identity();
    t.moved = std::max(t.moved, std::sqrt(shift.sse(t.at_rest) / t.at_rest.n));
  }
  ++frames_;
}

std::vector<KindChange> SequenceKinds::changes() const {
  std::vector<KindChange> out;
  for (const auto& [id, t] : tally_) {
    if (frames_ > 0 && t.at_rest.n > 0.0 && t.moved < t_static_)
      out.push_back(KindChange{id, ClusterKind::static_, t.moved / t_static_});
    else if (t.rigid_off && t.rigid > 0.0 && t.stretch <= 0.25 * t.rigid)
      out.push_back(KindChange{id, ClusterKind::stretched, t.stretch / t.rigid});
  }
  return out;
}

}  // namespace meshseq
