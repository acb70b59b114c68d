// Every k-th frame: the stride of a dynamic mesh whose motions are small against its noise
// (docs/method.md, "Slow motions: every k-th frame"). Under noise T_static is set by the
// noise, so a long sequence of small steps moves under the thresholds at every step though
// its parts move far over the sequence; every k-th frame makes a step k times longer while its
// noise stays that of two frames. Both front ends choose the stride the same way:
//
// 1. strides(n): k = 1, 2, 4, ... leaving at least kMinStrideSteps steps; with one only, k = 1;
// 2. strides_worth_trying: unless the steps already see nearly all of the motion (at least
//    kSeenShare of the vertices that move by more than T_static over the longest window move
//    by more than it at one step), every k is segmented (by the front end);
// 3. sequence_errors: each segmentation's clusters fitted by their kinds' models from frame 0
//    to kStrideErrorFrames frames spread over the sequence; pick_stride: the smallest k within
//    kStrideErrorRatio of the best, with the text segmentation.json gives as its derivation.
//
// Inputs: `at(k)`, the vertices of input frame k (every frame has frame 0's); thresholds in
// input units. Outputs in input units squared (errors) and as fractions (moving_fraction).
#pragma once
#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "meshseq/segmentation/cluster_kind.h"

namespace meshseq {

// Steps a stride must leave: the refinement and the whole-sequence stage compare motions over
// steps, and with fewer than four there is little to compare (a 12-frame sequence tries k = 2).
inline constexpr int kMinStrideSteps = 4;
// Longer steps are tried unless the steps already see nearly all of the motion. The gate only
// saves the cost of the tries (the error makes the choice). Measured (docs/method.md): a
// skinned animation moves nearly every vertex at every step (the horse 0.999 of 1.0); where the
// steps miss parts they see far less (the slow 120- and 300-frame tubes 0.14-0.24 of 0.68-0.82,
// a 60-frame one whose steps cut it badly, ARI 0.84, 0.34 of 0.67).
inline constexpr double kSeenShare = 0.9;
// A stride wins when its segmentation explains the sequence within this factor of the best one
// tried. Segmentations that see every part differ by tens of per cent in this error (the horse
// at k = 1, 2, 4: 1.06, 0.78, 1.12 x 1e-4 of the diagonal squared); one that misses parts is off
// by one to three orders of magnitude (the slow tubes at k = 1: 90-3500 x the best).
inline constexpr double kStrideErrorRatio = 2.0;
// Windows over which the moving fraction is measured and frames over which an error is summed,
// spread evenly, so that the cost does not grow with the sequence.
inline constexpr int kStrideWindows = 8;
inline constexpr int kStrideErrorFrames = 64;

using FrameVertices = std::function<std::vector<Eigen::Vector3d>(std::size_t)>;

// The frames a stride k keeps of a sequence of n: 0, k, 2k, ... and the last.
std::vector<int> stride_frames(std::size_t n, int k);
// 1, 2, 4, ...: every stride that leaves at least kMinStrideSteps steps of n frames.
std::vector<int> strides(std::size_t n);
// `count` whole numbers spread evenly from a to b (rounded, without repeats).
std::vector<std::size_t> spread(std::size_t a, std::size_t b, std::size_t count);
// Fraction of the vertices that move by more than t_static from frame i to i + k, averaged
// over kStrideWindows windows spread along the sequence.
double moving_fraction(const FrameVertices& at, std::size_t n, double t_static, int k);

struct StrideGate {
  bool try_strides = false;  // the tries are worth making
  double seen = 0.0;         // moving fraction over one step
  double over = 0.0;         // over the longest stride
  int longest = 1;
};
StrideGate strides_worth_trying(const FrameVertices& at, std::size_t n, double t_static);

// For each segmentation (labels of the frame-0 vertices, kind of each final cluster): the mean
// squared residual a vertex of its clusters fitted by their kinds' models from frame 0 to
// kStrideErrorFrames frames spread over the sequence. Each frame is read once.
std::vector<double> sequence_errors(const FrameVertices& at, std::size_t n,
                                    const std::vector<std::vector<int>>& labels,
                                    const std::vector<std::map<int, ClusterKind>>& kinds);

struct StrideChoice {
  int k = 1;
  std::string how;  // the derivation, as segmentation.json gives it
};
// Without tries (gate.try_strides false, or one stride only): k = 1 and why.
StrideChoice stride_without_tries(const StrideGate& gate, std::size_t n);
// The smallest of `ks` whose error is within kStrideErrorRatio of the best; diag scales the
// errors in the text.
StrideChoice pick_stride(const StrideGate& gate, const std::vector<int>& ks, const std::vector<double>& errors,
                         double diag);
// A registered sequence's stride: every k of strides(n) is segmented (no gate: the tries cost
// little beside the matching) and the smallest k whose SurfaceMisfit share is within
// kStrideErrorRatio of the best wins (surface_misfit.h). One stride only: stride_without_tries.
StrideChoice pick_registered_stride(const std::vector<int>& ks, const std::vector<double>& shares);

}  // namespace meshseq
