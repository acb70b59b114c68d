#include "meshseq/segmentation/part_split.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <set>

#include "meshseq/segmentation/decompose.h"

namespace meshseq {

namespace {
// Sums over the points x of a set with the y side empty, so that Motion::sse gives sum |L x + b|^2.
FitSums x_only(const FitSums& S) {
  FitSums o;
  o.n = S.n;
  o.sx = S.sx;
  o.sxx = S.sxx;
  return o;
}
}  // namespace

PartSplit::PartSplit(const Adjacency& adj, std::vector<int> labels, std::map<int, ClusterKind> kind_of,
                   const std::vector<Eigen::Vector3d>& X0, int next_id, std::size_t min_size, double t_transf,
                   int max_passes)
    : adj_(adj), labels_(std::move(labels)), kind_of_(std::move(kind_of)), frame0_(X0), next_id_(next_id),
      min_size_(std::max<std::size_t>(min_size, 3)), t_transf_(t_transf), max_passes_(max_passes) {
  residual_.assign(frame0_.points.size(), 0.0);
  for (int l : labels_) kind_of_.emplace(l, ClusterKind::rigid);
}

void PartSplit::add_frame(const std::vector<Eigen::Vector3d>& Xf) {
  if (Xf.size() != frame0_.points.size()) throw std::invalid_argument("PartSplit: one position per frame-0 vertex");
  if (pass_ == 0) {
    std::map<int, FitSums> S;
    for (std::size_t v = 0; v < frame0_.points.size(); ++v) S[labels_[v]].add(frame0_.points[v], frame0_(Xf[v]));
    std::map<int, Motion> M;
    for (const auto& [id, s] : S) {
      M[id] = fit_motion(kind_of_.at(id), s);
      sse_[id] += M[id].sse(s);
    }
    for (std::size_t v = 0; v < frame0_.points.size(); ++v)
      residual_[v] += (M[labels_[v]].apply(frame0_.points[v]) - frame0_(Xf[v])).squaredNorm();
    sums_.push_back(std::move(S));
  } else {
    for (auto& c : candidates_) {
      if (c.done) continue;
      const ClusterKind kind = kind_of_.at(c.cluster);
      FitSums S[2];
      for (std::size_t k = 0; k < c.members.size(); ++k) S[c.side[k] ? 1 : 0].add(frame0_.points[c.members[k]], frame0_(Xf[c.members[k]]));
      const Motion M0 = fit_motion(kind, S[0]), M1 = fit_motion(kind, S[1]);
      for (std::size_t k = 0; k < c.members.size(); ++k) {
        const int v = c.members[k];
        const Eigen::Vector3d y = frame0_(Xf[v]);
        c.r0[k] += (M0.apply(frame0_.points[v]) - y).squaredNorm();
        c.r1[k] += (M1.apply(frame0_.points[v]) - y).squaredNorm();
      }
      Motion d;
      d.L = M1.L - M0.L;
      d.b = M1.b - M0.b;
      const FitSums& small = S[1].n <= S[0].n ? S[1] : S[0];
      c.diff.push_back(small.n > 0 ? std::sqrt(d.sse(x_only(small)) / small.n) : 0.0);
    }
  }
  ++frame_;
}

// Candidates: every moving cluster big enough for two pieces of min_size; the piece to cut
// starts as the ball of min_size vertices (breadth first, inside the cluster) around the
// vertex its cluster explains worst.
void PartSplit::start_candidates() {
  std::map<int, std::vector<int>> members;
  slot_.assign(labels_.size(), -1);
  for (std::size_t v = 0; v < labels_.size(); ++v) {
    auto& m = members[labels_[v]];
    slot_[v] = static_cast<int>(m.size());
    m.push_back(static_cast<int>(v));
  }
  for (auto& [id, m] : members) {
    if (kind_of_.at(id) == ClusterKind::static_ || m.size() < 2 * min_size_) continue;
    Candidate c;
    c.cluster = id;
    c.members = m;
    std::size_t worst = 0;
    for (std::size_t k = 1; k < m.size(); ++k)
      if (residual_[m[k]] > residual_[m[worst]]) worst = k;
    c.side.assign(m.size(), 0);
    std::queue<int> q;
    q.push(m[worst]);
    c.side[worst] = 1;
    std::size_t taken = 1;
    while (!q.empty() && taken < min_size_) {
      const int v = q.front();
      q.pop();
      for (int u : adj_.neighbours(v)) {
        if (labels_[u] != id || c.side[slot_[u]] || taken >= min_size_) continue;
        c.side[slot_[u]] = 1;
        ++taken;
        q.push(u);
      }
    }
    c.r0.assign(m.size(), 0.0);
    c.r1.assign(m.size(), 0.0);
    candidates_.push_back(std::move(c));
  }
}

// Every member to the side whose motion explains it better; then each side keeps its largest
// connected piece (the rest goes to the other side). Returns whether any member moved.
bool PartSplit::reassign(Candidate& c) {
  std::vector<char> side(c.members.size());
  for (std::size_t k = 0; k < side.size(); ++k) side[k] = c.r1[k] < c.r0[k] ? 1 : 0;
  for (char s : {char(1), char(0)}) {
    std::vector<int> subset;
    for (std::size_t k = 0; k < side.size(); ++k)
      if (side[k] == s) subset.push_back(c.members[k]);
    const auto comps = connected_components(adj_, subset);
    if (comps.size() < 2) continue;
    const auto big = std::max_element(comps.begin(), comps.end(),
                                      [](const auto& x, const auto& y) { return x.size() < y.size(); });
    for (auto it = comps.begin(); it != comps.end(); ++it)
      if (it != big)
        for (int v : *it) side[slot_[v]] = s ? 0 : 1;
  }
  const bool moved = side != c.side;
  c.side = std::move(side);
  return moved;
}

bool PartSplit::end_pass() {
  frame_ = 0;
  if (pass_++ == 0) {
    start_candidates();
    if (candidates_.empty()) {
      decide();
      return false;
    }
    return true;
  }
  bool more = false;
  for (auto& c : candidates_) {
    if (c.done) continue;
    c.split_sse = 0.0;
    for (std::size_t k = 0; k < c.members.size(); ++k) c.split_sse += c.side[k] ? c.r1[k] : c.r0[k];
    const std::vector<char> evaluated = c.side;
    const bool moved = reassign(c);
    if (!moved || pass_ > max_passes_) {
      c.side = evaluated;  // the sides whose error was measured
      c.done = true;
      continue;
    }
    std::fill(c.r0.begin(), c.r0.end(), 0.0);
    std::fill(c.r1.begin(), c.r1.end(), 0.0);
    c.diff.clear();
    more = true;
  }
  if (!more) decide();
  return more;
}

void PartSplit::decide() {
  // The best split whose pieces are both at least min_size.
  const Candidate* best = nullptr;
  double gain = 0.0;
  for (const auto& c : candidates_) {
    const auto cut = static_cast<std::size_t>(std::count(c.side.begin(), c.side.end(), 1));
    if (cut < min_size_ || c.members.size() - cut < min_size_) continue;
    // The pieces must move apart by more than the tolerance at some frame: below it, the
    // split fits noise (and the steps were right not to cut).
    if (c.diff.empty() || *std::max_element(c.diff.begin(), c.diff.end()) <= t_transf_) continue;
    const double g = sse_.at(c.cluster) - c.split_sse;
    if (g > gain) {
      gain = g;
      best = &c;
    }
  }
  if (!best) return;
  // The cheapest merge of two adjacent moving clusters of one kind (two static clusters merge
  // for nothing under the identity: no yardstick).
  std::set<std::pair<int, int>> pairs;
  for (std::size_t v = 0; v < labels_.size(); ++v)
    for (int u : adj_.neighbours(static_cast<int>(v))) {
      const int a = labels_[v], b = labels_[u];
      if (a < b && kind_of_.at(a) == kind_of_.at(b) && kind_of_.at(a) != ClusterKind::static_) pairs.emplace(a, b);
    }
  double loss = std::numeric_limits<double>::infinity();
  std::pair<int, int> merge{-1, -1};
  for (const auto& [a, b] : pairs) {
    const ClusterKind kind = kind_of_.at(a);
    double l = 0.0;
    for (const auto& S : sums_) {
      const FitSums U = S.at(a) + S.at(b);
      l += fit_motion(kind, U).sse(U);
    }
    l -= sse_.at(a) + sse_.at(b);
    if (l < loss) {
      loss = l;
      merge = {a, b};
    }
  }
  if (merge.first < 0 || !(gain > loss)) return;
  Split s;
  s.parent = best->cluster;
  s.piece = next_id_;
  s.gain = gain;
  s.weakest[0] = merge.first;
  s.weakest[1] = merge.second;
  s.loss = loss;
  // diff[f] is frame f + 1: the step f made the difference.
  s.first_frame = static_cast<int>(std::find_if(best->diff.begin(), best->diff.end(),
                                                [&](double x) { return x > t_transf_; }) -
                                   best->diff.begin());
  for (std::size_t k = 0; k < best->members.size(); ++k)
    if (best->side[k]) labels_[best->members[k]] = s.piece;
  split_ = s;
}

}  // namespace meshseq
