// ClusterKind: what a cluster does over a frame step, and the motion model that fits it.
#pragma once
#include <string>
#include <vector>

#include "meshseq/fit/fit_sums.h"
#include "meshseq/fit/horn.h"
#include "meshseq/fit/residuals.h"
#include "meshseq/fit/stretch_fit.h"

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

}  // namespace meshseq
