#include "meshseq/segmentation/stride.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace meshseq {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

std::vector<int> stride_frames(std::size_t n, int k) {
  if (n == 0 || k < 1) throw std::invalid_argument("stride_frames: n >= 1 and k >= 1");
  std::vector<int> idx;
  for (std::size_t f = 0; f < n; f += static_cast<std::size_t>(k)) idx.push_back(static_cast<int>(f));
  if (static_cast<std::size_t>(idx.back()) + 1 != n) idx.push_back(static_cast<int>(n) - 1);
  return idx;
}

std::vector<int> strides(std::size_t n) {
  std::vector<int> out{1};
  while (n > 1 && (n - 1) / (2 * static_cast<std::size_t>(out.back())) >= static_cast<std::size_t>(kMinStrideSteps))
    out.push_back(2 * out.back());
  return out;
}

std::vector<std::size_t> spread(std::size_t a, std::size_t b, std::size_t count) {
  std::vector<std::size_t> out;
  if (count == 0 || b < a) return out;
  for (std::size_t j = 0; j < count; ++j) {
    const double t = count == 1 ? 0.0 : static_cast<double>(j) / static_cast<double>(count - 1);
    const auto v = static_cast<std::size_t>(std::llround(static_cast<double>(a) + t * static_cast<double>(b - a)));
    if (out.empty() || out.back() != v) out.push_back(v);
  }
  return out;
}

double moving_fraction(const FrameVertices& at, std::size_t n, double t_static, int k) {
  const auto K = static_cast<std::size_t>(k);
  if (n <= K) return 0.0;
  double sum = 0.0;
  const auto starts = spread(0, n - 1 - K, std::min<std::size_t>(kStrideWindows, n - K));
  for (std::size_t i : starts) {
    const auto a = at(i), b = at(i + K);
    std::size_t moved = 0;
    for (std::size_t v = 0; v < a.size(); ++v) moved += (b[v] - a[v]).norm() > t_static;
    sum += a.empty() ? 0.0 : static_cast<double>(moved) / static_cast<double>(a.size());
  }
  return starts.empty() ? 0.0 : sum / static_cast<double>(starts.size());
}

StrideGate strides_worth_trying(const FrameVertices& at, std::size_t n, double t_static) {
  StrideGate g;
  const auto ks = strides(n);
  g.longest = ks.back();
  if (ks.size() == 1) return g;
  g.seen = moving_fraction(at, n, t_static, 1);
  g.over = moving_fraction(at, n, t_static, g.longest);
  g.try_strides = g.seen < kSeenShare * g.over;
  return g;
}

std::vector<double> sequence_errors(const FrameVertices& at, std::size_t n,
                                    const std::vector<std::vector<int>>& labels,
                                    const std::vector<std::map<int, ClusterKind>>& kinds) {
  if (labels.size() != kinds.size()) throw std::invalid_argument("sequence_errors: one kind map per labelling");
  const auto V0 = at(0);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& x : V0) c += x;
  if (!V0.empty()) c /= static_cast<double>(V0.size());
  std::vector<double> total(labels.size(), 0.0);
  std::size_t count = 0;
  for (std::size_t f : spread(1, n - 1, std::min<std::size_t>(kStrideErrorFrames, n - 1))) {
    const auto Vf = at(f);
    if (Vf.size() != V0.size()) throw std::invalid_argument("sequence_errors: every frame needs frame 0's vertices");
    for (std::size_t j = 0; j < labels.size(); ++j) {
      std::map<int, FitSums> sums;
      for (std::size_t v = 0; v < V0.size(); ++v) sums[labels[j][v]].add(V0[v] - c, Vf[v] - c);
      for (const auto& [id, S] : sums) {
        const auto k = kinds[j].find(id);
        total[j] += fit_motion(k == kinds[j].end() ? ClusterKind::rigid : k->second, S).sse(S);
      }
    }
    count += V0.size();
  }
  for (auto& t : total) t /= static_cast<double>(std::max<std::size_t>(count, 1));
  return total;
}

StrideChoice stride_without_tries(const StrideGate& gate, std::size_t n) {
  if (strides(n).size() == 1)
    return {1, "1: " + std::to_string(n) + " frames leave no longer step with " + std::to_string(kMinStrideSteps) +
                   " steps or more"};
  return {1, "1: the steps see " + num(gate.seen) + " of the vertices move by more than t_static, " + num(gate.over) +
                 " over " + std::to_string(gate.longest) + " frames (at least " + num(kSeenShare) + " of it)"};
}

namespace {

// The smallest of ks whose error is within kStrideErrorRatio of the best, and the errors tried
// as text (each divided by `unit`).
int smallest_within(const std::vector<int>& ks, const std::vector<double>& errors, double unit, std::string& tried) {
  if (ks.empty() || ks.size() != errors.size()) throw std::invalid_argument("pick_stride: one error per stride");
  const double best = *std::min_element(errors.begin(), errors.end());
  int k = ks.back();
  for (std::size_t j = 0; j < ks.size(); ++j)
    if (errors[j] <= kStrideErrorRatio * best) {
      k = ks[j];
      break;
    }
  for (std::size_t j = 0; j < ks.size(); ++j)
    tried += (j ? ", k = " : "k = ") + std::to_string(ks[j]) + ": " + num(errors[j] / unit);
  return k;
}

}  // namespace

StrideChoice pick_stride(const StrideGate& gate, const std::vector<int>& ks, const std::vector<double>& errors,
                         double diag) {
  std::string tried;
  StrideChoice c{smallest_within(ks, errors, diag > 0 ? diag * diag : 1.0, tried), ""};
  c.how = std::to_string(c.k) + ": the steps see " + num(gate.seen) + " of the vertices move by more than t_static, " +
          num(gate.over) + " over " + std::to_string(gate.longest) + " frames (under " + num(kSeenShare) +
          " of it); the smallest stride whose clusters explain the sequence within " + num(kStrideErrorRatio) +
          " x the best (mean squared residual from frame 0, x diagonal^2: " + tried + ")";
  return c;
}

StrideChoice pick_registered_stride(const std::vector<int>& ks, const std::vector<double>& shares) {
  std::string tried;
  StrideChoice c{smallest_within(ks, shares, 1.0, tried), ""};
  c.how = std::to_string(c.k) + ": the smallest stride whose clusters explain the frames' own surfaces within " +
          num(kStrideErrorRatio) +
          " x the best (share of the vertices their kinds' models leave further than t_transf from the surfaces: " +
          tried + ")";
  return c;
}

}  // namespace meshseq
