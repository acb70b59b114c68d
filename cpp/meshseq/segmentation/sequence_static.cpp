#include "meshseq/segmentation/sequence_static.h"

#include <algorithm>
#include <stdexcept>

namespace meshseq {

SequenceStatic::SequenceStatic(const Adjacency& adj, std::vector<int> labels,
                               const std::map<int, ClusterKind>& kind_of, const std::vector<Eigen::Vector3d>& X0,
                               double t_static, std::size_t min_size)
    : adj_(adj), labels_(std::move(labels)), still_(labels_.size(), 0), passed_(labels_.size(), -1), X0_(X0),
      t_static_(t_static), min_size_(std::max<std::size_t>(1, min_size)) {
  if (labels_.size() != X0.size()) throw std::invalid_argument("SequenceStatic: one label per frame-0 vertex");
  if (!(t_static > 0.0)) throw std::invalid_argument("SequenceStatic: t_static must be > 0");
  for (std::size_t v = 0; v < labels_.size(); ++v) {
    const auto k = kind_of.find(labels_[v]);
    still_[v] = k != kind_of.end() && k->second == ClusterKind::static_;
  }
}

void SequenceStatic::add_frame(const std::vector<Eigen::Vector3d>& Xf) {
  if (Xf.size() != labels_.size()) throw std::invalid_argument("SequenceStatic: one position per frame-0 vertex");
  ++frame_;
  const double t2 = t_static_ * t_static_;
  for (std::size_t v = 0; v < Xf.size(); ++v)
    if (still_[v] && passed_[v] < 0 && (Xf[v] - X0_[v]).squaredNorm() >= t2) passed_[v] = frame_;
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
