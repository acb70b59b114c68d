// ClusterKind: what a cluster does over a frame step, and the motion model that fits it.
#pragma once
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "meshseq/fit/centred_points.h"
#include "meshseq/fit/fit_sums.h"
#include "meshseq/fit/horn.h"
#include "meshseq/fit/residuals.h"
#include "meshseq/fit/stretch_fit.h"
#include "meshseq/segmentation/label_slots.h"

namespace meshseq {

enum class ClusterKind { static_, stretched, rigid };

inline std::string to_string(ClusterKind k) {
  switch (k) {
    case ClusterKind::static_: return "static";
    case ClusterKind::stretched: return "stretched";
    case ClusterKind::rigid: return "rigid";
  }
  return "rigid";
}

// The motion of kind k fitted to the sums (identity for static).
inline Motion fit_motion(ClusterKind k, const FitSums& S) {
  switch (k) {
    case ClusterKind::static_: return Motion{};
    case ClusterKind::stretched: return fit_stretch(S);
    case ClusterKind::rigid: return fit_rigid(S);
  }
  return fit_rigid(S);
}

// One step of a region: the positions X of its vertices at frame i and their displaced
// points Y = X + D (the positions at frame i+1), indexed by frame-0 vertex.
struct StepPoints {
  const Points& X;
  const Points& Y;
};

template <class Indices>
FitSums sums_of(const Indices& idx, const StepPoints& P) {
  FitSums S;
  for (auto v : idx) S.add(P.X[v], P.Y[v]);
  return S;
}

// How far the rigid motion two sides of a cluster shared at one step (their sums `before`,
// relative to centre `c_before`) leaves each side at the next step (`a`, `b`, relative to
// `c_at`): the mean squared residual a vertex of each. The side left nearer went on with the
// motion; the other changed (the splits and SequenceDates decide by it).
inline std::pair<double, double> shared_motion_residuals(const FitSums& before, const Eigen::Vector3d& c_before,
                                                         const FitSums& a, const FitSums& b,
                                                         const Eigen::Vector3d& c_at) {
  Motion m = fit_rigid(before).uncentred(c_before);  // in input coordinates ...
  m.b = m.b + m.L * c_at - c_at;                     // ... then about c_at
  return {a.n > 0.0 ? m.sse(a) / a.n : 0.0, b.n > 0.0 ? m.sse(b) / b.n : 0.0};
}

// Two clusters trade their vertices: every label a becomes b and every b becomes a.
inline void trade_labels(std::vector<int>& labels, int a, int b) {
  for (int& l : labels)
    if (l == a) l = b;
    else if (l == b) l = a;
}

// One step's fit sums of every label's vertices: X[v] - c -> X[v] + D[v] - c, c the step's
// centroid (returned), so that the centred moments keep their precision (fit_sums.h). The
// whole-sequence stages (SequenceMerge, SequenceStretchMerge, SequenceDates) keep these per step.
inline std::map<int, FitSums> step_sums_by_label(const std::vector<int>& labels, const std::vector<Eigen::Vector3d>& X,
                                                 const std::vector<Eigen::Vector3d>& D, Eigen::Vector3d& c) {
  c = centroid(X);
  const LabelSlots slots(labels);
  const std::vector<FitSums> by_slot =
      sums_by_label(slots, [&](std::size_t v) { return Eigen::Vector3d(X[v] - c); },
                    [&](std::size_t v) { return Eigen::Vector3d(X[v] + D[v] - c); });
  std::map<int, FitSums> S;
  for (std::size_t j = 0; j < by_slot.size(); ++j) S.emplace_hint(S.end(), slots.ids[j], by_slot[j]);
  return S;
}

}  // namespace meshseq
