#include "meshseq/segmentation/thresholds.h"

#include <algorithm>
#include <cmath>

#include "meshseq/fit/horn.h"
#include "meshseq/fit/residuals.h"

namespace meshseq {

namespace {
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}
// `noise` over sigma_D for Gaussian noise: the median of a Maxwell length (1.5382 sigma_D) of
// D_v minus the mean of its k neighbours' (variance 1 + 1/k times D_v's).
double noise_over_sigma_d(double inv_valence) { return 1.5382 * std::sqrt(1.0 + inv_valence); }
}  // namespace

ThresholdEstimator::ThresholdEstimator(const TriangleMesh& frame0, bool registered, std::size_t sample,
                                       std::size_t reservoir)
    : adj_(frame0), diag_(bbox_diagonal(frame0.V)), registered_(registered),
      vertices_(frame0.V.size()), cap_(reservoir) {
  const std::size_t n = frame0.V.size();
  const std::size_t stride = std::max<std::size_t>(1, n / std::max<std::size_t>(1, sample));
  std::vector<int> mark(n, -1);
  for (std::size_t v = 0; v < n; v += stride) {
    sample_.push_back(static_cast<int>(v));
    std::vector<int> ring{static_cast<int>(v)};
    mark[v] = static_cast<int>(v);
    for (int u : adj_.neighbours(static_cast<int>(v))) {
      if (mark[u] != static_cast<int>(v)) { mark[u] = static_cast<int>(v); ring.push_back(u); }
      for (int w : adj_.neighbours(u))
        if (mark[w] != static_cast<int>(v)) { mark[w] = static_cast<int>(v); ring.push_back(w); }
    }
    rings_.push_back(std::move(ring));
    const auto k = adj_.neighbours(static_cast<int>(v)).size();
    inv_valence_ += k ? 1.0 / static_cast<double>(k) : 1.0;
  }
  if (!sample_.empty()) inv_valence_ /= static_cast<double>(sample_.size());
}

// Maxwell tail P(|e| > x sigma) = erfc(x / sqrt 2) + sqrt(2 / pi) x exp(-x^2 / 2); x_N solves
// P = 1 / N by bisection (it falls monotonically in x).
double ThresholdEstimator::noise_factor(double vertex_steps, double inv_valence) {
  const double target = 1.0 / std::max(vertex_steps, 2.0);
  auto tail = [](double x) { return std::erfc(x / std::sqrt(2.0)) + std::sqrt(2.0 / M_PI) * x * std::exp(-0.5 * x * x); };
  double lo = 0.0, hi = 40.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (tail(mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) / noise_over_sigma_d(inv_valence);
}

void ThresholdEstimator::add_step(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D) {
  ++steps_;
  // The turn of the whole sample at this step (registered: `turned`), about one sample vertex
  // to keep the sums well conditioned.
  Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();
  if (registered_ && !previous_.empty() && sample_.size() >= 3) {
    FitSums G;
    const Eigen::Vector3d c = X[sample_.front()];
    for (int v : sample_) G.add(X[v] - c, X[v] - c + D[v]);
    turn = fit_rigid(G).R;
  }
  for (std::size_t k = 0; k < sample_.size(); ++k) {
    const int v = sample_[k];
    // Reservoir sampling keeps the pool bounded however long the sequence. Where the sample
    // goes is drawn before it is measured (the same draws, in the same order), so that one the
    // pool would not keep costs nothing: on a long sequence most of them.
    ++seen_;
    std::size_t slot = pool_.size();
    if (pool_.size() >= cap_) {
      std::uniform_int_distribution<std::size_t> pick(0, seen_ - 1);
      slot = pick(rng_);
      if (slot >= cap_) continue;
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    const auto nb = adj_.neighbours(v);
    for (int u : nb) mean += D[u];
    Sample s;
    s.noise = nb.size() ? (D[v] - mean / static_cast<double>(nb.size())).norm() : 0.0;
    s.motion = D[v].norm();
    // Rigid fit of the 2-ring, relative to v to keep the sums well conditioned; its largest
    // residual. The buffers are reused: allocating them for every ring at every step took a
    // third of the pass (horse gallop: 0.18 -> 0.12 s, the same thresholds).
    FitSums S;
    std::vector<Eigen::Vector3d>& x = ring_x_;
    std::vector<Eigen::Vector3d>& y = ring_y_;
    x.clear();
    y.clear();
    for (int u : rings_[k]) {
      x.push_back(X[u] - X[v]);
      y.push_back(X[u] - X[v] + D[u]);
      S.add(x.back(), y.back());
    }
    const Motion m = fit_rigid(S);
    s.ring_max = 0.0;
    for (std::size_t j = 0; j < x.size(); ++j) s.ring_max = std::max(s.ring_max, (m.apply(x[j]) - y[j]).norm());
    s.temporal = registered_ && !previous_.empty() ? (D[v] - previous_[k]).norm() : -1.0;
    s.turned = registered_ && !previous_.empty() ? (D[v] - turn * previous_[k]).norm() : -1.0;
    if (slot == pool_.size())
      pool_.push_back(s);
    else
      pool_[slot] = s;
  }
  if (registered_) {
    previous_.resize(sample_.size());
    for (std::size_t k = 0; k < sample_.size(); ++k) previous_[k] = D[sample_[k]];
  }
}

Thresholds ThresholdEstimator::estimate() const {
  Thresholds t;
  t.diag = diag_;
  t.samples = pool_.size();
  std::vector<double> noise;
  noise.reserve(pool_.size());
  for (const auto& s : pool_) noise.push_back(s.noise);
  t.noise = quantile(noise, 0.5);
  t.registered = registered_;
  std::vector<double> temporal, turned;
  for (const auto& s : pool_)
    if (s.temporal >= 0.0) {
      temporal.push_back(s.temporal);
      turned.push_back(s.turned);
    }
  t.temporal_samples = temporal.size();
  t.temporal = quantile(temporal, 0.5);
  const double turned_median = quantile(turned, 0.5);
  if (turned_median < 0.5 * t.temporal) {
    t.temporal_plain = t.temporal;
    t.temporal = turned_median;
  }
  t.vertex_steps = static_cast<double>(vertices_) * static_cast<double>(std::max<std::size_t>(steps_, 1));
  t.noise_factor = noise_factor(t.vertex_steps, inv_valence_);
  // sigma_D = sqrt 2 sigma. Never below what t_static's floor stands for (the noise a floor of
  // 1e-5 x diag would be c x): a clean sequence measures a noise of 0, and its fits are exact
  // only to that precision.
  t.sigma = std::max(t.noise, 1e-5 * diag_ / t.noise_factor) / (noise_over_sigma_d(inv_valence_) * std::sqrt(2.0));
  t.t_static = std::max({t.noise_factor * t.noise, 1.285 * t.temporal, 1e-5 * diag_});
  std::vector<double> ring;
  for (const auto& s : pool_)
    if (s.motion >= t.t_static) ring.push_back(s.ring_max);
  t.moving_samples = ring.size();
  t.ring_p90 = quantile(ring, 0.90);
  t.t_transf = std::max({t.ring_p90, t.t_static, 1e-4 * diag_});
  return t;
}

}  // namespace meshseq
