#include "meshseq/segmentation/sequence_stretch_merge.h"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "meshseq/fit/centred_points.h"
#include "meshseq/fit/stretch_fit.h"

namespace meshseq {

SequenceStretchMerge::SequenceStretchMerge(const Adjacency& adj, std::vector<int> labels,
                                           std::map<int, ClusterKind> kind_of, std::map<int, int> first_of,
                                           const std::vector<Eigen::Vector3d>& X0)
    : adj_(adj), labels_(std::move(labels)), centre0_(centroid(X0)) {
  if (labels_.size() != X0.size()) throw std::invalid_argument("SequenceStretchMerge: one label per frame-0 vertex");
  X0_.reserve(X0.size());
  for (const auto& x : X0) X0_.push_back(x - centre0_);
  for (int id : labels_) {
    auto it = clusters_.find(id);
    if (it == clusters_.end()) {
      const auto k = kind_of.find(id);
      const auto f = first_of.find(id);
      it = clusters_.emplace(id, Cluster{k == kind_of.end() ? ClusterKind::rigid : k->second,
                                         f == first_of.end() ? 0 : f->second, 0.0, {}, {}}).first;
    }
    it->second.n += 1.0;
  }
}

void SequenceStretchMerge::add_frame(const std::vector<Eigen::Vector3d>& Xf) {
  if (Xf.size() != labels_.size()) throw std::invalid_argument("SequenceStretchMerge: one position per frame-0 vertex");
  for (auto& [id, c] : clusters_) c.frames.emplace_back();
  for (std::size_t v = 0; v < Xf.size(); ++v) clusters_.at(labels_[v]).frames.back().add(X0_[v], Xf[v] - centre0_);
}

void SequenceStretchMerge::add_step(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D) {
  if (X.size() != labels_.size() || D.size() != labels_.size())
    throw std::invalid_argument("SequenceStretchMerge: one position and displacement per frame-0 vertex");
  Eigen::Vector3d c;
  auto S = step_sums_by_label(labels_, X, D, c);
  for (auto& [id, cl] : clusters_) cl.steps.push_back(S[id]);
}

bool SequenceStretchMerge::passes(const std::vector<FitSums>& a, ClusterKind ka, const std::vector<FitSums>& b,
                                  ClusterKind kb, double& fit, double& gain) {
  double stretch = 0.0, rigid = 0.0, apart = 0.0, stretched_apart = 0.0;
  for (std::size_t f = 0; f < a.size(); ++f) {
    const FitSums S = a[f] + b[f];
    stretch += fit_stretch(S).sse(S);
    rigid += fit_rigid(S).sse(S);
    const double own_a = fit_motion(ka, a[f]).sse(a[f]), own_b = fit_motion(kb, b[f]).sse(b[f]);
    apart += own_a + own_b;
    // Each apart at its best: its own motion or a stretch of its own.
    stretched_apart += std::min(own_a, fit_stretch(a[f]).sse(a[f])) + std::min(own_b, fit_stretch(b[f]).sse(b[f]));
  }
  if (a.empty() || !(apart > 0.0) || !(rigid > 0.0)) return false;
  fit = stretch / apart;
  gain = stretch / rigid;
  // (1e-9 apart: the rounding of fits that are exact, as one stretch of slices can be.)
  return fit <= kStretchMergeFit && gain <= kStretchMergeGain &&
         stretch <= kStretchMergeApart * stretched_apart + 1e-9 * apart;
}

std::vector<Merge> SequenceStretchMerge::merge() {
  std::vector<Merge> done;
  for (;;) {
    const auto pairs = adjacent_label_pairs(adj_, labels_);
    double best_fit = kStretchMergeFit, best_gain = 0.0;
    std::pair<int, int> pick{-1, -1};
    for (const auto& [a, b] : pairs) {
      const Cluster& A = clusters_.at(a);
      const Cluster& B = clusters_.at(b);
      if (A.kind == ClusterKind::static_ || B.kind == ClusterKind::static_) continue;
      double fit_f = 0.0, gain_f = 0.0, fit_s = 0.0, gain_s = 0.0;
      if (!passes(A.frames, A.kind, B.frames, B.kind, fit_f, gain_f) ||
          !passes(A.steps, A.kind, B.steps, B.kind, fit_s, gain_s))
        continue;
      const double fit = std::max(fit_f, fit_s);
      if (fit <= best_fit) {
        best_fit = fit;
        best_gain = gain_f;
        pick = {a, b};
      }
    }
    if (pick.first < 0) break;
    auto [keep, gone] = pick;
    if (clusters_.at(gone).first < clusters_.at(keep).first ||
        (clusters_.at(gone).first == clusters_.at(keep).first && clusters_.at(gone).n > clusters_.at(keep).n))
      std::swap(keep, gone);
    Cluster& k = clusters_.at(keep);
    const Cluster& g = clusters_.at(gone);
    for (std::size_t f = 0; f < k.frames.size(); ++f) k.frames[f] += g.frames[f];
    for (std::size_t f = 0; f < k.steps.size(); ++f) k.steps[f] += g.steps[f];
    k.n += g.n;
    if (k.kind != ClusterKind::stretched) {
      made_[keep] = best_gain;
      k.kind = ClusterKind::stretched;
    } else if (made_.count(keep)) {
      made_[keep] = best_gain;
    }
    made_.erase(gone);
    clusters_.erase(gone);
    for (int& l : labels_)
      if (l == gone) l = keep;
    done.push_back(Merge{gone, keep, best_fit});
  }
  kinds_.clear();
  for (const auto& [id, gain] : made_) kinds_.push_back(KindChange{id, ClusterKind::stretched, gain, "stretch merge"});
  return done;
}

}  // namespace meshseq
