#include "meshseq/segmentation/sequence_merge.h"

#include <cmath>
#include <iterator>
#include <map>
#include <set>
#include <stdexcept>

#include "meshseq/fit/centred_points.h"
#include "meshseq/segmentation/steps_bound.h"

namespace meshseq {

SequenceMerge::SequenceMerge(const Adjacency& adj, std::vector<int> labels, std::map<int, ClusterKind> kind_of,
                             std::map<int, int> first_of, const std::vector<Eigen::Vector3d>& X0, double error,
                             double limit, bool windows)
    : adj_(adj), labels_(std::move(labels)), centre0_(centroid(X0)), error_(error), limit_(limit),
      windows_(windows) {
  if (labels_.size() != X0.size()) throw std::invalid_argument("SequenceMerge: one label per frame-0 vertex");
  if (!(error > 0.0)) throw std::invalid_argument("SequenceMerge: the step error must be > 0");
  for (std::size_t v = 0; v < labels_.size(); ++v) {
    const int id = labels_[v];
    auto it = clusters_.find(id);
    if (it == clusters_.end()) {
      const auto k = kind_of.find(id);
      const auto f = first_of.find(id);
      it = clusters_.emplace(id, Cluster{k == kind_of.end() ? ClusterKind::rigid : k->second,
                                         f == first_of.end() ? 0 : f->second, {}, {}, {}, {}}).first;
    }
    it->second.frame0.add(X0[v] - centre0_, Eigen::Vector3d::Zero());
  }
}

void SequenceMerge::add_step(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D) {
  if (X.size() != labels_.size() || D.size() != labels_.size())
    throw std::invalid_argument("SequenceMerge: one position and displacement per frame-0 vertex");
  Eigen::Vector3d c;
  auto S = step_sums_by_label(labels_, X, D, c);
  step_centres_.push_back(c);
  for (auto& [id, cl] : clusters_) cl.steps.push_back(S[id]);
}

// T_k = W_k o T_(k-1), W_k the step's fitted motion in input coordinates.
void SequenceMerge::compose(Cluster& c) const {
  c.composed.assign(c.steps.size(), Affine{});
  c.motions.assign(c.steps.size(), Motion{});
  Affine T;
  for (std::size_t k = 0; k < c.steps.size(); ++k) {
    c.motions[k] = fit_motion(c.kind, c.steps[k]).uncentred(step_centres_[k]);
    T = T.then(c.motions[k]);
    c.composed[k] = T;
  }
}

double SequenceMerge::ratio(const Cluster& a, const Cluster& b) const {
  const FitSums S = a.frame0 + b.frame0;  // x relative to centre0_, y = 0
  double worst = 0.0;
  for (std::size_t k = 0; k < a.composed.size(); ++k) {
    // (T_A - T_B)(x), its squared norm summed from S.
    const double rms = std::sqrt(centred_difference(a.composed[k], b.composed[k], centre0_).sse(S) / S.n);
    worst = std::max(worst, over_steps_bound(rms, error_, static_cast<double>(k + 1)));
  }
  return windows_ ? std::max(worst, window_ratio(a, b)) : worst;
}

double SequenceMerge::window_ratio(const Cluster& a, const Cluster& b) const {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    Affine Ua, Ub;  // composed from frame s to frame k + 1, going back: U_s = U_s+1 o W_s
    for (std::size_t s = k + 1; s-- > 0;) {
      Ua = Ua.after(a.motions[s]);
      Ub = Ub.after(b.motions[s]);
      const FitSums X = x_only(a.steps[s] + b.steps[s]);  // both clusters' positions at frame s
      if (!(X.n > 0.0)) continue;
      const double rms = std::sqrt(centred_difference(Ua, Ub, step_centres_[s]).sse(X) / X.n);
      worst = std::max(worst, over_steps_bound(rms, error_, static_cast<double>(k - s + 1)));
    }
  }
  return worst;
}

bool SequenceMerge::apart_from_still(int a, int b) const {
  const bool a_still = clusters_.at(a).kind == ClusterKind::static_;
  const bool b_still = clusters_.at(b).kind == ClusterKind::static_;
  return a_still != b_still && moving_.count(a_still ? b : a) > 0;
}

std::vector<Merge> SequenceMerge::merge() {
  std::vector<Merge> done;
  if (step_centres_.empty()) return done;
  for (auto& [id, c] : clusters_) compose(c);
  std::map<std::pair<int, int>, double> known;  // a pair's ratio, until a merge changes one of the two
  for (;;) {
    const auto pairs = adjacent_label_pairs(adj_, labels_);
    double best = limit_;
    std::pair<int, int> pick{-1, -1};
    for (const auto& [a, b] : pairs) {
      if (apart_from_still(a, b)) continue;
      auto it = known.find({a, b});
      if (it == known.end()) it = known.emplace(std::pair{a, b}, ratio(clusters_.at(a), clusters_.at(b))).first;
      const double r = it->second;
      if (r < best) {
        best = r;
        pick = {a, b};
      }
    }
    if (pick.first < 0) break;
    auto [keep, gone] = pick;
    const Cluster& ka = clusters_.at(keep);
    const Cluster& kb = clusters_.at(gone);
    if (kb.first < ka.first || (kb.first == ka.first && kb.frame0.n > ka.frame0.n)) std::swap(keep, gone);
    Cluster& k = clusters_.at(keep);
    const Cluster& g = clusters_.at(gone);
    k.frame0 += g.frame0;
    for (std::size_t s = 0; s < k.steps.size(); ++s) k.steps[s] += g.steps[s];
    compose(k);
    if (moving_.count(gone)) moving_.insert(keep);
    clusters_.erase(gone);
    for (auto it = known.begin(); it != known.end();) {
      const auto [a, b] = it->first;
      it = a == keep || b == keep || a == gone || b == gone ? known.erase(it) : std::next(it);
    }
    for (int& l : labels_)
      if (l == gone) l = keep;
    done.push_back(Merge{gone, keep, best});
  }
  return done;
}

}  // namespace meshseq
