#include "meshseq/segmentation/sequence_dates.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <limits>
#include <stdexcept>

#include "meshseq/fit/horn.h"
#include "meshseq/segmentation/steps_bound.h"

namespace meshseq {

SequenceDates::SequenceDates(const Adjacency& adj, std::vector<int> labels, std::map<int, ClusterKind> kind_of, std::map<int, int> first_of,
                             std::map<int, int> parent_of, double error, double limit, int pause_steps,
                             bool compose_back)
    : labels_(std::move(labels)),
      adjacent_(adjacent_label_pairs(adj, labels_)),
      error_(error),
      limit_(limit),
      pause_steps_(pause_steps),
      compose_back_(compose_back) {
  if (!(error > 0.0)) throw std::invalid_argument("SequenceDates: the step error must be > 0");
  for (const auto& [id, parent] : parent_of)
    if (parent < 0) root_ids_.insert(id);
  for (int id : labels_) {
    if (clusters_.count(id)) continue;
    const auto k = kind_of.find(id);
    const auto f = first_of.find(id);
    const auto p = parent_of.find(id);
    clusters_.emplace(id, Cluster{k == kind_of.end() ? ClusterKind::rigid : k->second,
                                  f == first_of.end() ? 0 : f->second, p == parent_of.end() ? -1 : p->second, {}});
  }
}

void SequenceDates::add_step(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D) {
  if (X.size() != labels_.size() || D.size() != labels_.size())
    throw std::invalid_argument("SequenceDates: one position and displacement per frame-0 vertex");
  Eigen::Vector3d c;
  auto S = step_sums_by_label(labels_, X, D, c);
  centres_.push_back(c);
  for (auto& [id, cl] : clusters_) cl.steps.push_back(S[id]);
}

bool SequenceDates::child_keeps_motion(const Cluster& c, const Cluster& p, std::size_t j) const {
  if (j < 1 || j >= c.steps.size()) return false;
  const FitSums& cj = c.steps[j];
  const FitSums& pj = p.steps[j];
  if (!(cj.n > 0.0) || !(pj.n > 0.0)) return false;
  // The parent's side must have left the shared motion by more than a step's error, and the
  // child's side stayed at least twice as near (two sides that both went on do not trade).
  const auto [child, parent] =
      shared_motion_residuals(c.steps[j - 1] + p.steps[j - 1], centres_[j - 1], cj, pj, centres_[j]);
  return parent > error_ * error_ && child < 0.5 * parent;
}

bool SequenceDates::child_goes_on(int side, const Cluster& c, const Cluster& p, std::size_t j) const {
  if (side == 0) return child_keeps_motion(c, p, j);
  return side > 0 && ratio(c, p, j) > limit_;  // and the two parted at step j
}

std::set<int> SequenceDates::region_at(int id, int step) const {
  std::set<int> region{id};
  for (const auto& [q, cq] : clusters_) {
    // q was part of id at `step` when it was cut from it (or from such a cluster) later.
    bool within = false;
    for (int at = q, hops = 0; at >= 0 && hops <= static_cast<int>(clusters_.size()); ++hops) {
      const auto it = clusters_.find(at);
      if (it == clusters_.end() || it->second.first <= step) break;
      if (it->second.parent == id) {
        within = true;
        break;
      }
      at = it->second.parent;
    }
    if (within) region.insert(q);
  }
  return region;
}

bool SequenceDates::borders_other(const std::set<int>& side, const std::set<int>& other) const {
  for (const auto& [a, b] : adjacent_) {
    const bool a_in = side.count(a) > 0, b_in = side.count(b) > 0;
    if (a_in == b_in) continue;
    const int out = a_in ? b : a;
    if (other.count(out) == 0) return true;
  }
  return false;
}

int SequenceDates::chain_side(const std::set<int>& child, const std::set<int>& parent, bool parent_root) const {
  const bool child_out = borders_other(child, parent);
  const bool parent_out = parent_root || borders_other(parent, child);
  return child_out == parent_out ? 0 : child_out ? 1 : -1;
}

bool SequenceDates::borders(int a, int b) const { return adjacent_.count({std::min(a, b), std::max(a, b)}) > 0; }

std::vector<const SequenceDates::Cluster*> SequenceDates::bordering(int id, const std::set<int>& except) const {
  std::vector<const Cluster*> out;
  for (const auto& [q, cq] : clusters_)
    if (q != id && except.count(q) == 0 && borders(id, q)) out.push_back(&cq);
  return out;
}

// The child and its parent trade vertices: labels, fit sums, kinds and the adjacency between clusters.
void SequenceDates::trade(int child, int parent) {
  trade_labels(labels_, child, parent);
  auto swap_id = [&](int l) { return l == child ? parent : l == parent ? child : l; };
  std::set<std::pair<int, int>> adjacent;
  for (const auto& [a, b] : adjacent_) {
    const int x = swap_id(a), y = swap_id(b);
    adjacent.emplace(std::min(x, y), std::max(x, y));
  }
  adjacent_ = std::move(adjacent);
  std::swap(clusters_.at(child).steps, clusters_.at(parent).steps);
  std::swap(clusters_.at(child).kind, clusters_.at(parent).kind);
}

double SequenceDates::ratio(const Cluster& c, const Cluster& p, std::size_t step) const {
  if (c.steps[step].n <= 0.0) return 0.0;
  const Motion mc = fit_motion(c.kind, c.steps[step]);
  const Motion mp = fit_motion(p.kind, p.steps[step]);
  Motion d;  // on positions relative to the step's centre, as the fits are
  d.L = mc.L - mp.L;
  d.b = mc.b - mp.b;
  return difference_ratio(c, static_cast<int>(step), 1, d);
}

std::pair<int, double> SequenceDates::date_back(const Cluster& c, const std::vector<const Cluster*>& against,
                                                int lowest) const {
  int to = c.first;
  double least = std::numeric_limits<double>::infinity();
  int alike = 0;  // consecutive steps at which c moved as one of them
  for (int j = std::min<int>(c.first, static_cast<int>(c.steps.size())) - 1; j >= lowest && !against.empty(); --j) {
    double r = std::numeric_limits<double>::infinity();
    for (const Cluster* q : against) r = std::min(r, ratio(c, *q, static_cast<std::size_t>(j)));
    if (!(r > limit_)) {
      if (++alike > pause_steps_) break;
      continue;
    }
    alike = 0;
    to = j;
    least = std::min(least, r);
  }
  return {to, least};
}

std::vector<std::pair<int, int>> SequenceDates::still_roots() {
  std::vector<std::pair<int, int>> out;
  for (auto& [id, c] : clusters_) {
    if (c.kind != ClusterKind::static_ || c.first <= 0 || c.parent < 0) continue;
    const auto p = clusters_.find(c.parent);
    if (p == clusters_.end()) {  // the root is gone: the still side is what is left of it
      if (root_ids_.count(c.parent) == 0) continue;
      still_dates_.push_back(DateChange{id, c.first, 0, 0.0});
      c.first = 0;
      continue;
    }
    if (p->first == id || p->second.parent >= 0 || p->second.kind == ClusterKind::static_) continue;
    // The root moved as the still side did (within the limit) at every step before the two
    // parted: the cut's step, or the earliest of the steps just before it at which they had
    // already parted (a step cuts once the parting passes T_transf, which may be a step late).
    // A root that parted from step 0 on was never still.
    int parted = std::min<int>(c.first, static_cast<int>(c.steps.size()));
    while (parted > 0 && ratio(p->second, c, static_cast<std::size_t>(parted - 1)) > limit_) --parted;
    if (parted == 0) continue;
    bool alike = true;
    for (int j = 0; j < parted && alike; ++j) alike = !(ratio(p->second, c, static_cast<std::size_t>(j)) > limit_);
    if (!alike) continue;
    trade(id, c.parent);
    out.emplace_back(id, c.parent);
  }
  return out;
}

std::vector<DateChange> SequenceDates::dates() {
  std::vector<DateChange> out = still_dates_;
  for (auto& [id, c] : clusters_) {  // by id: parents first
    // Against its parent when that is final and borders it; else against every final cluster
    // that borders it (it parted from all of them).
    std::vector<const Cluster*> against;
    int lowest = 0;
    const auto p = clusters_.find(c.parent);
    const bool by_parent = c.parent >= 0 && p != clusters_.end() && p->first != id && borders(id, c.parent);
    if (by_parent) {
      against.push_back(&p->second);
      lowest = std::max(p->second.first, 0);
    } else {
      against = bordering(id, {});
    }
    if (against.empty()) continue;
    auto [to, least] = date_back(c, against, lowest);
    // A slow parting before that (a part pushed along before it turns): with the motions
    // composed over the steps before `to`, from the start of the window that parts most (the
    // latest over the clusters it is dated against), when that passes the bound against each
    // of them and the child moved by its own model within the step error there.
    if (compose_back_ && to > lowest && to <= static_cast<int>(c.steps.size())) {
      // Against every one of them: from the latest of their windows' starts.
      int start = lowest;
      double most = std::numeric_limits<double>::infinity();
      for (const Cluster* q : against) {
        const auto [s, r] = parting_start(c, *q, lowest, to - 1);
        start = std::max(start, s);
        most = std::min(most, r);
      }
      if (start < to && most > limit_ && moved_by_own_model(c, start, to - 1)) std::tie(to, least) = std::pair{start, most};
    }
    // The parent as it was at `to`: with the clusters cut from it after that step. A chain of
    // three whose middle was cut last has the far end as the middle's parent, which the middle
    // does not border; at `to` it did.
    Cluster parent{ClusterKind::rigid, 0, -1, {}};
    std::set<int> own, parent_region;
    if (c.parent >= 0 && p != clusters_.end() && p->first != id) {
      own = region_at(id, to);
      for (int q : region_at(c.parent, to))
        if (own.count(q) == 0) parent_region.insert(q);
      parent = p->second;
      for (int q : parent_region)
        if (q != c.parent)
          for (std::size_t j = 0; j < parent.steps.size(); ++j) parent.steps[j] += clusters_.at(q).steps[j];
    }
    const bool by_region =
        std::any_of(parent_region.begin(), parent_region.end(), [&](int q) { return borders(id, q); });
    // The chain rule on the two sides as they were at `to`; a root (the cluster of frame 0, no
    // parent) stands for the rest of the body.
    const int side = by_region ? chain_side(own, parent_region, parent.parent < 0) : 0;
    // The side that went on (at the step before `to` the two moved alike) keeps the parent: a
    // child that did, dated back or not, trades vertices.
    const bool trades = by_region && c.kind == ClusterKind::rigid &&
                        parent.kind == ClusterKind::rigid && parent.first < to &&
                        !(ratio(c, parent, static_cast<std::size_t>(to - 1)) > limit_) &&
                        child_goes_on(side, c, parent, static_cast<std::size_t>(to));
    // A child nearer the rest of the body than its parent, the chain's end (a neck cut from the
    // cluster of the head, which nodded first), that does not trade: its own motion is the one
    // that parted from the rest of the body, and it is dated against its other neighbours.
    if (by_parent && !trades && side > 0) std::tie(to, least) = date_back(c, bordering(id, parent_region), 0);
    if (to < c.first || trades) {
      DateChange change{id, c.first, to, to < c.first ? least : 0.0};
      if (trades) {
        trade(id, c.parent);
        change.traded = c.parent;
      }
      out.push_back(change);
      c.first = to;
    }
  }
  return out;
}


double SequenceDates::difference_ratio(const Cluster& c, int from, int steps, const Motion& d) const {
  const FitSums& S = c.steps[from];
  if (!(S.n > 0.0)) return 0.0;
  const FitSums x = x_only(S);  // c's positions at frame `from`, relative to that step's centre
  return over_steps_bound(std::sqrt(d.sse(x) / x.n), error_, steps);
}

Motion SequenceDates::step_motion(const Cluster& c, int step) const {
  return fit_motion(c.kind, c.steps[step]).uncentred(centres_[step]);
}

std::pair<int, double> SequenceDates::parting_start(const Cluster& c, const Cluster& q, int lowest, int end) const {
  // Composed from frame s to frame end + 1, going back: T_s..end = T_s+1..end o W_s.
  int start = end + 1;
  double most = 0.0;
  Affine Uc, Uq;
  for (int s = end; s >= lowest; --s) {
    Uc = Uc.after(step_motion(c, s));
    Uq = Uq.after(step_motion(q, s));
    const double r = difference_ratio(c, s, end - s + 1, centred_difference(Uc, Uq, centres_[s]));
    if (r > most) std::tie(start, most) = std::pair{s, r};
  }
  return {start, most};
}

std::pair<int, double> SequenceDates::parting_step(const Cluster& c, const Cluster& q, int from) const {
  const int steps = static_cast<int>(c.steps.size());
  if (from < 0 || from >= steps) return {steps, 0.0};
  Affine Tc, Tq;  // composed from frame `from` to frame k + 1
  for (int k = from; k < steps; ++k) {
    Tc = Tc.then(step_motion(c, k));
    Tq = Tq.then(step_motion(q, k));
    // Parted by step k: from the start of the window ending at k that parts most.
    if (difference_ratio(c, from, k - from + 1, centred_difference(Tc, Tq, centres_[from])) > limit_)
      return parting_start(c, q, from, k);
  }
  return {steps, 0.0};
}

bool SequenceDates::moved_by_own_model(const Cluster& c, int from, int end) const {
  double sse = 0.0, n = 0.0;
  for (int j = from; j <= end; ++j) {
    const FitSums& S = c.steps[j];
    sse += fit_motion(c.kind, S).sse(S);
    n += S.n;
  }
  return n > 0.0 && sse / n <= error_ * error_;
}

std::vector<DateChange> SequenceDates::ends(const std::function<bool(const DateChange&)>& take) {
  std::vector<DateChange> out;
  for (auto& [id, c] : clusters_) {
    if (c.kind == ClusterKind::static_) continue;
    int next = -1, count = 0;  // the final clusters that border it
    for (const auto& [q, cq] : clusters_)
      if (q != id && borders(id, q)) next = q, ++count;
    if (count != 1) continue;
    const Cluster& q = clusters_.at(next);
    const auto [to, ratio] = parting_step(c, q, std::max(c.first, 0));
    // Not when the neighbour's own motion began there: then the parting is its date, not c's.
    if (to <= c.first || to >= static_cast<int>(c.steps.size()) || q.first >= to) continue;
    const DateChange change{id, c.first, to, ratio, -1, next};
    if (!take(change)) continue;
    out.push_back(change);
    c.first = to;
  }
  return out;
}

}  // namespace meshseq
