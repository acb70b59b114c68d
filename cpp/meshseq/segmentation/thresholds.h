// ThresholdEstimator: defaults for t_static and t_transf derived from the data.
//
// Construction  frame0 (V, F): a fixed sample of at most `sample` vertices and their
//               2-rings on frame 0's mesh.
// add_step(X, D)  the same arrays as Segmenter::add_step, one step at a time (a first
//               pass over the sequence; memory is bounded by a reservoir of samples).
// estimate()    Thresholds in input units, with the figures they came from:
//   noise    median over samples and steps of |D_v - mean of D over v's neighbours|:
//            a smooth motion (rigid, skinned, stretched) leaves it near 0, measurement
//            noise does not.
//   t_static = max(c noise, 1e-5 diag): a static vertex moves no more than the noise.
//            c is the level, in units of noise, that one still vertex's displacement passes
//            once in N = vertices x steps for Gaussian noise: its length is Maxwell
//            distributed with sigma_D per coordinate, noise is its median (1.538 sigma_D)
//            times sqrt(1 + 1/k) (k: v's neighbours), so c = x_N / (1.538 sqrt(1 + mean 1/k))
//            with P(|e| > x_N sigma_D) = 1 / N (noise_factor; about 3 for 10^4 to 10^6).
//   ring_p90 90th percentile, over the samples that move (|D| >= t_static), of the largest
//            residual of the best rigid fit of the sample's 2-ring: the non-rigidity of
//            all but the 10 % least rigid neighbourhoods (smooth skinning deformation
//            falls below it; sharp joints and stretched areas, the few % of an
//            articulated surface where motions meet, above it).
//   t_transf = max(ring_p90, t_static, 1e-4 diag): never below the noise, so that noise
//            alone does not stop a rigid cluster from growing.
// For a registered sequence (registered = true) the displacements carry the registration's
// error, which is smooth (it comes from CPD's field) and so escapes `noise`, but is
// independent between pairs:
//   temporal median over samples and consecutive steps of |D_i - D_(i-1)| of a tracked
//            vertex: about sqrt 2 x the typical error, plus how much the motion changes
//            from one step to the next;
//   turned   the same median of |D_i - R_i D_(i-1)|, R_i the rotation of the whole sample's
//            rigid fit at step i: an object that turns as a whole by R a step has
//            D_i = R D_(i-1), which the plain difference reads as 2 sin(angle / 2) |D| of
//            change. Used as temporal when it is under half the plain median (the turn then
//            dominates the reading; `temporal_plain` keeps the plain one); otherwise the two
//            read the same error and the plain one stays (measured on every sequence above).
//   t_static = max(c noise, 1.285 temporal, 1e-5 diag): 1.285 temporal is the 95th
//            percentile of the error's length when it is Gaussian (the median of the
//            difference of two such errors is 1.285 times smaller), so that 95 % of the
//            vertices that do not move pass the static test.
// ring_p90 and t_transf follow from t_static as above.
// See docs/method.md ("Data-derived thresholds") for why these and not others.
#pragma once
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "meshseq/mesh.h"
#include "meshseq/segmentation/adjacency.h"

namespace meshseq {

struct Thresholds {
  double t_static = 0.0;
  double t_transf = 0.0;
  double noise = 0.0;
  double noise_factor = 0.0;  // c above
  double sigma = 0.0;         // the positions' noise per coordinate: max(noise, 1e-5 diag / c) / (1.538 sqrt 2 sqrt(1 + mean 1/k))
  double vertex_steps = 0.0;  // N above
  double ring_p90 = 0.0;
  double temporal = 0.0;  // registered sequences only (0 otherwise)
  double temporal_plain = 0.0;  // the plain median when the turned one replaced it (else 0)
  double diag = 0.0;
  std::size_t samples = 0;         // (vertex, step) samples behind noise
  std::size_t moving_samples = 0;  // of them, moving: behind ring_p90
  std::size_t temporal_samples = 0;  // (vertex, step > 0) samples behind temporal
  bool registered = false;
};

class ThresholdEstimator {
 public:
  explicit ThresholdEstimator(const TriangleMesh& frame0, bool registered = false, std::size_t sample = 2000,
                              std::size_t reservoir = 200000);
  void add_step(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D);
  Thresholds estimate() const;
  // c for N vertex-steps and a mean 1/k (see noise_factor above).
  static double noise_factor(double vertex_steps, double inv_valence);

 private:
  struct Sample {
    double noise;     // |D_v - mean D of neighbours|
    double motion;    // |D_v|
    double ring_max;  // largest residual of the rigid fit of the 2-ring
    double temporal;  // |D_v - D_v of the step before| (registered, steps > 0), else -1
    double turned;    // |D_v - R D_v of the step before|, R the whole sample's turn, else -1
  };
  Adjacency adj_;
  double diag_;
  std::vector<int> sample_;
  std::vector<std::vector<int>> rings_;
  bool registered_;
  std::size_t vertices_;
  std::size_t steps_ = 0;
  double inv_valence_ = 0.0;  // mean over the sample of 1 / (number of neighbours)
  std::vector<Eigen::Vector3d> previous_;  // per sample: D at the step before (registered)
  std::vector<Sample> pool_;
  std::size_t cap_;
  std::size_t seen_ = 0;
  std::mt19937_64 rng_{12345};
  std::vector<Eigen::Vector3d> ring_x_, ring_y_;  // add_step's 2-ring, kept to reuse its storage
};

}  // namespace meshseq
