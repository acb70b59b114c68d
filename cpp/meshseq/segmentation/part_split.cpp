#include "meshseq/segmentation/part_split.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <set>

#include "meshseq/segmentation/decompose.h"
#include "meshseq/segmentation/label_slots.h"

namespace meshseq {

PartSplit::PartSplit(const Adjacency& adj, std::vector<int> labels, std::map<int, ClusterKind> kind_of,
                   const std::vector<Eigen::Vector3d>& X0, int next_id, std::size_t min_size, double t_transf,
                   int max_passes, double noise_per_pair)
    : adj_(adj), labels_(std::move(labels)), kind_of_(std::move(kind_of)), frame0_(X0), next_id_(next_id),
      min_size_(std::max<std::size_t>(min_size, 3)), t_transf_(t_transf), max_passes_(max_passes),
      noise_per_pair_(noise_per_pair) {
  residual_.assign(frame0_.points.size(), 0.0);
  for (int l : labels_) kind_of_.emplace(l, ClusterKind::rigid);
  for (const auto& x : frame0_.points) extent2_ += x.squaredNorm();
  extent2_ /= static_cast<double>(std::max<std::size_t>(1, frame0_.points.size()));
}

void PartSplit::add_frame(const std::vector<Eigen::Vector3d>& Xf) { add(frame0_, Xf); }

void PartSplit::add_pair(const std::vector<Eigen::Vector3d>& A, const std::vector<Eigen::Vector3d>& B) {
  if (A.size() != frame0_.points.size()) throw std::invalid_argument("PartSplit: one position per frame-0 vertex");
  steps_ = true;
  add(CentredPoints(A), B);
}

// Every fit from `from` to `to` (both in from's reference): frame 0 -> f, or one step.
void PartSplit::add(const CentredPoints& from, const std::vector<Eigen::Vector3d>& Xf) {
  if (Xf.size() != from.points.size()) throw std::invalid_argument("PartSplit: one position per frame-0 vertex");
  // Every vertex's position in from's reference, once for all the fits below.
  std::vector<Eigen::Vector3d> Y(Xf.size());
  for (std::size_t v = 0; v < Xf.size(); ++v) Y[v] = from(Xf[v]);
  if (pass_ == 0) {
    const LabelSlots slots(labels_);
    const std::vector<FitSums> S =
        sums_by_label(slots, [&](std::size_t v) { return from.points[v]; }, [&](std::size_t v) { return Y[v]; });
    std::vector<Motion> M(S.size());
    std::map<int, FitSums> by_id;
    for (std::size_t j = 0; j < S.size(); ++j) {
      const int id = slots.ids[j];
      M[j] = fit_motion(kind_of_.at(id), S[j]);
      sse_[id] += M[j].sse(S[j]);
      by_id.emplace_hint(by_id.end(), id, S[j]);
    }
    for (std::size_t v = 0; v < from.points.size(); ++v)
      residual_[v] += (M[slots.slot[v]].apply(from.points[v]) - Y[v]).squaredNorm();
    sums_.push_back(std::move(by_id));
  } else {
    // From frame 0 (add_frame), the x half of each side's sums holds for the whole pass: the
    // sides change only between passes.
    const bool same_x = &from == &frame0_;
    for (auto& c : candidates_) {
      if (c.done) continue;
      const ClusterKind kind = kind_of_.at(c.clusters[0]);
      const int K = c.sides();
      std::vector<FitSums> S(K);
      if (same_x) {
        if (frame_ == 0) {
          c.x_sums.assign(K, FitSums{});
          for (std::size_t k = 0; k < c.members.size(); ++k) c.x_sums[c.side[k]].add_x(from.points[c.members[k]]);
        }
        S = c.x_sums;
        for (std::size_t k = 0; k < c.members.size(); ++k)
          S[c.side[k]].add_y(from.points[c.members[k]], Y[c.members[k]]);
      } else {
        for (std::size_t k = 0; k < c.members.size(); ++k)
          S[c.side[k]].add(from.points[c.members[k]], Y[c.members[k]]);
      }
      std::vector<Motion> M(K);
      for (int j = 0; j < K; ++j) M[j] = fit_motion(kind, S[j]);
      for (std::size_t k = 0; k < c.members.size(); ++k) {
        const int v = c.members[k];
        for (int j = 0; j < K; ++j) c.r[j][k] += (M[j].apply(from.points[v]) - Y[v]).squaredNorm();
      }
      // RMS, over the points x of `over`, of |(Ma - Mb) x|: how far two sides' motions are there.
      auto apart = [&](const Motion& Ma, const Motion& Mb, const FitSums& over) {
        Motion d;
        d.L = Ma.L - Mb.L;
        d.b = Ma.b - Mb.b;
        return over.n > 0 ? std::sqrt(d.sse(x_only(over)) / over.n) : 0.0;
      };
      if (K == 2) {
        c.diff.push_back(apart(M[1], M[0], S[1].n <= S[0].n ? S[1] : S[0]));
      } else {  // the piece must move apart from both sides
        c.diff.push_back(std::min(apart(M[1], M[0], S[1]), apart(M[1], M[2], S[1])));
      }
    }
  }
  ++frame_;
}

void PartSplit::add_candidate(std::vector<int> clusters, std::vector<int> members, std::vector<char> side) {
  Candidate c;
  c.clusters = std::move(clusters);
  c.members = std::move(members);
  c.side = std::move(side);
  c.r.assign(c.sides(), std::vector<double>(c.members.size(), 0.0));
  candidates_.push_back(std::move(c));
}

// Candidates. A split: every moving cluster big enough for two pieces of min_size; the piece
// starts as the ball of min_size vertices (breadth first, inside the cluster) around the
// vertex its cluster explains worst. A piece between: every pair of adjacent moving clusters of
// one kind big enough for three; the piece starts as the vertices of either on their common
// boundary, grown ring by ring inside the pair until it has min_size.
void PartSplit::start_candidates(const std::set<std::pair<int, int>>& pairs) {
  std::map<int, std::vector<int>> members;
  slot_.assign(labels_.size(), -1);
  for (std::size_t v = 0; v < labels_.size(); ++v) {
    auto& m = members[labels_[v]];
    slot_[v] = static_cast<int>(m.size());
    m.push_back(static_cast<int>(v));
  }
  for (auto& [id, m] : members) {
    if (kind_of_.at(id) == ClusterKind::static_ || m.size() < 2 * min_size_) continue;
    std::size_t worst = 0;
    for (std::size_t k = 1; k < m.size(); ++k)
      if (residual_[m[k]] > residual_[m[worst]]) worst = k;
    std::vector<char> side(m.size(), 0);
    std::queue<int> q;
    q.push(m[worst]);
    side[worst] = 1;
    std::size_t taken = 1;
    while (!q.empty() && taken < min_size_) {
      const int v = q.front();
      q.pop();
      for (int u : adj_.neighbours(v)) {
        if (labels_[u] != id || side[slot_[u]] || taken >= min_size_) continue;
        side[slot_[u]] = 1;
        ++taken;
        q.push(u);
      }
    }
    add_candidate({id}, m, std::move(side));
    if (could_never_pay(candidates_.back())) candidates_.pop_back();
  }
  for (const auto& [a, b] : pairs) {
    const auto& ma = members.at(a);
    const auto& mb = members.at(b);
    if (ma.size() + mb.size() < 3 * min_size_ || ma.size() < min_size_ || mb.size() < min_size_) continue;
    std::vector<int> all = ma;
    all.insert(all.end(), mb.begin(), mb.end());
    auto at = [&](int v) { return labels_[v] == a ? slot_[v] : static_cast<int>(ma.size()) + slot_[v]; };
    std::vector<char> side(all.size(), 0);
    for (std::size_t k = ma.size(); k < all.size(); ++k) side[k] = 2;
    std::vector<int> ring;
    for (int v : all)
      for (int u : adj_.neighbours(v))
        if ((labels_[u] == a || labels_[u] == b) && labels_[u] != labels_[v]) {
          ring.push_back(v);
          break;
        }
    std::size_t taken = 0;
    while (!ring.empty() && taken < min_size_) {
      std::vector<int> next;
      for (int v : ring) {
        if (side[at(v)] == 1) continue;
        side[at(v)] = 1;
        ++taken;
        for (int u : adj_.neighbours(v))
          if ((labels_[u] == a || labels_[u] == b) && side[at(u)] != 1) next.push_back(u);
      }
      ring.swap(next);
    }
    add_candidate({a, b}, std::move(all), std::move(side));
    if (could_never_pay(candidates_.back())) candidates_.pop_back();
  }
}

// Every member to the side whose motion explains it better; then each side keeps its largest
// connected piece (the rest goes to the best other side). Returns whether any member moved.
bool PartSplit::reassign(Candidate& c) {
  const int K = c.sides();
  std::vector<char> side(c.members.size());
  // The piece (side 1) must earn each vertex: where another side explains it as well, up to
  // rounding (1e-9 of the error, or 1e-12 of the squared extent a frame: a part that moves
  // exactly rigidly leaves ~1e-30), the vertex stays out of it, and ties do not follow the
  // last bits of the fits.
  const double floor = 1e-12 * extent2_ * static_cast<double>(std::max<std::size_t>(1, frames_));
  auto best_side = [&](std::size_t k, int except) {
    int best = -1;
    for (int j = 0; j < K; ++j)
      if (j != except && (best < 0 || c.r[j][k] < c.r[best][k])) best = j;
    if (best == 1)
      for (int j = 0; j < K; ++j)
        if (j != 1 && j != except && c.r[j][k] <= c.r[1][k] * (1.0 + 1e-9) + floor) return static_cast<char>(j);
    return static_cast<char>(best);
  };
  for (std::size_t k = 0; k < side.size(); ++k) side[k] = best_side(k, -1);
  std::vector<int> at(labels_.size(), -1);
  for (std::size_t k = 0; k < c.members.size(); ++k) at[c.members[k]] = static_cast<int>(k);
  for (int s = 0; s < K; ++s) {
    std::vector<int> subset;
    for (std::size_t k = 0; k < side.size(); ++k)
      if (side[k] == s) subset.push_back(c.members[k]);
    const auto comps = connected_components(adj_, subset);
    if (comps.size() < 2) continue;
    const auto big = std::max_element(comps.begin(), comps.end(),
                                      [](const auto& x, const auto& y) { return x.size() < y.size(); });
    for (auto it = comps.begin(); it != comps.end(); ++it)
      if (it != big)
        for (int v : *it) side[at[v]] = best_side(at[v], s);
  }
  const bool moved = side != c.side;
  c.side = std::move(side);
  return moved;
}

bool PartSplit::end_pass() {
  if (pass_ == 0) frames_ = frame_;
  frame_ = 0;
  if (pass_++ == 0) {
    const auto pairs = adjacent_moving_pairs();
    price_merges(pairs);
    start_candidates(pairs);
    if (candidates_.empty()) {
      decide();
      return false;
    }
    return true;
  }
  bool more = false;
  for (auto& c : candidates_) {
    if (c.done) continue;
    double sse = 0.0;
    for (std::size_t k = 0; k < c.members.size(); ++k) sse += c.r[c.side[k]][k];
    // Lloyd's steps lower the error, except where keeping each side connected moves members
    // back: a pass that does not lower it ends the search with the best sides measured, and so
    // does one that lowers it by less than 1 % (the last members trading places at a boundary
    // change the gain by less than that, not which candidate wins).
    const bool first = c.best.empty();
    const bool better = first || sse < c.split_sse;
    const bool settling = !first && sse > 0.99 * c.split_sse;
    if (better) {
      c.split_sse = sse;
      c.best = c.side;
      c.best_diff = c.diff;
    }
    const bool moved = better && !settling && reassign(c);
    if (!moved || pass_ > max_passes_) {
      c.side = c.best;  // the best sides measured, with their differences
      c.diff = c.best_diff;
      c.done = true;
      continue;
    }
    for (auto& r : c.r) std::fill(r.begin(), r.end(), 0.0);
    c.diff.clear();
    more = true;
  }
  // A candidate that could not gain more than another has gained already stops here (counting
  // gains that pay the yardstick: until one does, a candidate may still pay by the noise).
  double reached = -std::numeric_limits<double>::infinity();
  for (const auto& c : candidates_) {
    const double g = gain_of(c);
    if (g > loss_) reached = std::max(reached, g);
  }
  more = false;
  for (auto& c : candidates_) {
    if (c.done) continue;
    if (upper_bound(c) <= reached) {
      c.side = c.best;
      c.diff = c.best_diff;
      c.done = true;
      continue;
    }
    more = true;
  }
  if (!more) decide();
  return more;
}

// How far apart the piece's motion must be from its sides' (RMS over the piece): t_transf (the
// per-step tolerance, over the sequence); for a piece the noise pays for, the RMS residual one
// point keeps under the noise alone. The noise rule has already found its sides rigid up to the
// noise and their union not; t_transf scales with a step's motion, and would ask of the motion
// since frame 0 more the faster the frame rate falls (the horse at every second frame: the upper
// neck 0.96 x t_transf apart at most, 2.0 x at every frame).
double PartSplit::apart_level(bool noise_paid) const {
  return noise_paid ? std::sqrt(noise_per_pair_) : t_transf_;
}

// How many frames (steps) must see the piece apart: one since frame 0, kStepsApart step by step.
int PartSplit::frames_apart() const { return steps_ ? kStepsApart : 1; }

// The gain of a candidate's best sides, or -infinity when they do not qualify: every side of
// min_size (for a piece the noise pays for, noise_paid, of any size when a relaxation sizes it),
// and the piece's motion apart from the others' by more than apart_level at some frame, or at
// kStepsApart steps (below it the split fits noise, or one pair's error, and the steps were
// right not to cut).
double PartSplit::gain_of(const Candidate& c, bool noise_paid) const {
  const bool any_piece_size = noise_paid && sized_by_relaxation_;
  if (c.best.empty()) return -std::numeric_limits<double>::infinity();
  for (int j = 0; j < c.sides(); ++j) {
    const auto size = static_cast<std::size_t>(std::count(c.best.begin(), c.best.end(), j));
    if (size < min_size_ && !(any_piece_size && j == 1)) return -std::numeric_limits<double>::infinity();
  }
  const double level = apart_level(noise_paid);
  const auto apart = std::count_if(c.best_diff.begin(), c.best_diff.end(), [&](double x) { return x > level; });
  if (apart < frames_apart()) return -std::numeric_limits<double>::infinity();
  return upper_bound(c) - c.split_sse;
}

// What a candidate could gain at most: all the error of the clusters it is cut from.
double PartSplit::upper_bound(const Candidate& c) const {
  double g = 0.0;
  for (int id : c.clusters) g += sse_.at(id);
  return g;
}

// Whether a candidate could pay neither by the yardstick (all its clusters' error is below it)
// nor by the noise (its clusters are rigid up to the noise already).
bool PartSplit::could_never_pay(const Candidate& c) const {
  if (upper_bound(c) > loss_) return false;
  return !(noise_per_pair_ > 0.0) || upper_bound(c) <= noise_budget(c);
}

double PartSplit::noise_budget(const Candidate& c) const {
  return kNoiseMargin * noise_per_pair_ * static_cast<double>(c.members.size()) * static_cast<double>(frames_);
}

// Whether the candidate's clusters are not rigid up to the noise and its best sides are.
bool PartSplit::rigid_within_noise(const Candidate& c) const {
  if (!(noise_per_pair_ > 0.0) || c.best.empty()) return false;
  return upper_bound(c) > noise_budget(c) && c.split_sse <= noise_budget(c);
}

// The pairs of adjacent moving clusters of one kind: the merges that price the yardstick (two
// static clusters merge for nothing under the identity: no yardstick) and the pairs a piece
// between may be cut from.
std::set<std::pair<int, int>> PartSplit::adjacent_moving_pairs() const {
  std::set<std::pair<int, int>> pairs;
  for (const auto& [a, b] : adjacent_label_pairs(adj_, labels_))
    if (kind_of_.at(a) == kind_of_.at(b) && kind_of_.at(a) != ClusterKind::static_) pairs.emplace(a, b);
  return pairs;
}

// The cheapest of those merges, from the sums of pass 0, leaving out the boundaries of pieces
// the noise paid for.
void PartSplit::price_merges(const std::set<std::pair<int, int>>& pairs) {
  loss_ = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : pairs) {
    if (unpriced_.count(a) || unpriced_.count(b)) continue;
    const ClusterKind kind = kind_of_.at(a);
    double l = 0.0;
    for (const auto& S : sums_) {
      const FitSums U = S.at(a) + S.at(b);
      l += fit_motion(kind, U).sse(U);
    }
    l -= sse_.at(a) + sse_.at(b);
    if (l < loss_) {
      loss_ = l;
      merge_ = {a, b};
    }
  }
}

void PartSplit::decide() {
  const Candidate* best = nullptr;
  double gain = 0.0;
  for (const auto& c : candidates_) {
    const double g = gain_of(c);
    if (g > gain) {
      gain = g;
      best = &c;
    }
  }
  bool within_noise = false;
  if (!best || merge_.first < 0 || !(gain > loss_)) {
    // The yardstick does not pay: the best candidate that leaves its sides rigid up to the noise.
    best = nullptr;
    gain = 0.0;
    for (const auto& c : candidates_) {
      const double g = gain_of(c, true);
      if (g > gain && rigid_within_noise(c)) {
        gain = g;
        best = &c;
      }
    }
    if (!best) return;
    within_noise = true;
  }
  const double loss = loss_;
  const std::pair<int, int> merge = merge_;
  Split s;
  s.parent = best->clusters[0];
  if (best->clusters.size() == 2) {  // the parent is the cluster the piece took most from
    std::size_t from_first = 0, cut = 0;
    for (std::size_t k = 0; k < best->members.size(); ++k)
      if (best->side[k] == 1) {
        ++cut;
        from_first += labels_[best->members[k]] == best->clusters[0];
      }
    s.parent = 2 * from_first >= cut ? best->clusters[0] : best->clusters[1];
    s.between = s.parent == best->clusters[0] ? best->clusters[1] : best->clusters[0];
  }
  s.piece = next_id_;
  s.within_noise = within_noise;
  s.gain = gain;
  s.weakest[0] = merge.first;
  s.weakest[1] = merge.second;
  s.loss = loss;
  // diff[f] is frame f + 1: the step f made the difference.
  s.first_frame = static_cast<int>(std::find_if(best->diff.begin(), best->diff.end(),
                                                [&](double x) { return x > apart_level(within_noise); }) -
                                   best->diff.begin());
  for (std::size_t k = 0; k < best->members.size(); ++k) {
    const int side = best->side[k];
    labels_[best->members[k]] = side == 1 ? s.piece : best->clusters[side == 0 ? 0 : best->clusters.size() - 1];
  }
  split_ = s;
}

}  // namespace meshseq
