#include "meshseq/segmentation/sequence_static.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <iterator>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "meshseq/fit/horn.h"

namespace meshseq {

SequenceStatic::SequenceStatic(const Adjacency& adj, std::vector<int> labels,
                               const std::map<int, ClusterKind>& kind_of, const std::vector<Eigen::Vector3d>& X0,
                               double t_static, std::size_t min_size, const std::set<int>& rigid)
    : adj_(adj), labels_(std::move(labels)), still_(labels_.size(), 0), passed_(labels_.size(), -1), X0_(X0),
      t_static_(t_static), min_size_(std::max<std::size_t>(1, min_size)) {
  if (labels_.size() != X0.size()) throw std::invalid_argument("SequenceStatic: one label per frame-0 vertex");
  if (!(t_static > 0.0)) throw std::invalid_argument("SequenceStatic: t_static must be > 0");
  for (std::size_t v = 0; v < labels_.size(); ++v) {
    const auto k = kind_of.find(labels_[v]);
    if (k == kind_of.end()) continue;
    still_[v] = k->second == ClusterKind::static_;
    if (k->second == ClusterKind::rigid && rigid.count(labels_[v]))
      rigid_[labels_[v]].push_back(static_cast<int>(v));
  }
  // A cluster smaller than two pieces cannot hold a piece and a rest that fits it.
  for (auto it = rigid_.begin(); it != rigid_.end();)
    it = it->second.size() < 2 * min_size_ ? rigid_.erase(it) : std::next(it);
  // The starts of the trimmed fits: the quarters of each cluster along its long axis (frame 0).
  for (const auto& [id, members] : rigid_) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int v : members) mean += X0_[v];
    mean /= static_cast<double>(members.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (int v : members) C += (X0_[v] - mean) * (X0_[v] - mean).transpose();
    const Eigen::Vector3d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvectors().col(2);
    std::vector<int> order(members.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return axis.dot(X0_[members[a]]) < axis.dot(X0_[members[b]]);
    });
    auto& starts = starts_[id];
    for (std::size_t q = 0; q < 4; ++q)
      starts.emplace_back(order.begin() + static_cast<std::ptrdiff_t>(q * order.size() / 4),
                          order.begin() + static_cast<std::ptrdiff_t>((q + 1) * order.size() / 4));
  }
}

void SequenceStatic::add_frame(const std::vector<Eigen::Vector3d>& Xf) {
  if (Xf.size() != labels_.size()) throw std::invalid_argument("SequenceStatic: one position per frame-0 vertex");
  ++frame_;
  const double t2 = t_static_ * t_static_;
  for (std::size_t v = 0; v < Xf.size(); ++v)
    if (still_[v] && passed_[v] < 0 && (Xf[v] - X0_[v]).squaredNorm() >= t2) passed_[v] = frame_;
  for (const auto& [id, members] : rigid_) {
    // Trimmed rigid fit, frame 0 -> f, about the cluster's first vertex (for conditioning),
    // started from each quarter of the cluster along its long axis in turn: a slow end can
    // pass for a turn of the whole, and a fit started from all of it may settle between the
    // two. The start whose kept half fits best wins.
    const Eigen::Vector3d c0 = X0_[members.front()], cf = Xf[members.front()];
    double best = std::numeric_limits<double>::infinity();
    residual_.resize(members.size());
    for (const auto& start : starts_.at(id)) {
      std::vector<char> keep(members.size(), 0);
      for (int k : start) keep[k] = 1;
      for (int round = 0; round <= 4; ++round) {
        FitSums S;
        for (std::size_t k = 0; k < members.size(); ++k)
          if (keep[k]) S.add(X0_[members[k]] - c0, Xf[members[k]] - cf);
        const Motion m = fit_rigid(S);
        for (std::size_t k = 0; k < members.size(); ++k)
          residual_[k] = (m.apply(X0_[members[k]] - c0) - (Xf[members[k]] - cf)).squaredNorm();
        sorted_ = residual_;
        const auto half = sorted_.begin() + static_cast<std::ptrdiff_t>(sorted_.size() / 2);
        std::nth_element(sorted_.begin(), half, sorted_.end());
        if (round == 4) {
          const double kept = std::accumulate(sorted_.begin(), half, 0.0);
          if (kept < best) {
            best = kept;
            best_residual_ = residual_;
          }
          break;
        }
        for (std::size_t k = 0; k < members.size(); ++k) keep[k] = residual_[k] <= *half;
      }
    }
    for (std::size_t k = 0; k < members.size(); ++k)
      if (passed_[members[k]] < 0 && best_residual_[k] >= t2) passed_[members[k]] = frame_;
  }
}

std::vector<MovingPiece> SequenceStatic::pieces() const {
  std::vector<MovingPiece> out;
  std::vector<char> seen(labels_.size(), 0);
  for (std::size_t s = 0; s < labels_.size(); ++s) {
    if (passed_[s] < 0 || seen[s]) continue;
    MovingPiece p{labels_[s], -1, {}, 0};
    std::vector<int> stack{static_cast<int>(s)};
    seen[s] = 1;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      p.members.push_back(v);
      for (int u : adj_.neighbours(v))
        if (!seen[u] && passed_[u] >= 0 && labels_[u] == p.parent) {
          seen[u] = 1;
          stack.push_back(u);
        }
    }
    if (p.members.size() < min_size_) continue;
    std::sort(p.members.begin(), p.members.end());
    std::vector<int> frames;
    frames.reserve(p.members.size());
    for (int v : p.members) frames.push_back(passed_[v]);
    std::nth_element(frames.begin(), frames.begin() + frames.size() / 2, frames.end());
    p.first_frame = std::max(0, frames[frames.size() / 2] - 1);  // frame f: the step f - 1 made it
    out.push_back(std::move(p));
  }
  std::sort(out.begin(), out.end(), [](const MovingPiece& a, const MovingPiece& b) {
    return a.members.size() > b.members.size();
  });
  return out;
}

}  // namespace meshseq
