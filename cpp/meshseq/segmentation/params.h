// Params: every option of the segmentation, one name from the command line
// (--t-static, --t-transf, --error, --neighbours, --min-cluster,
// --relax-rounds, --merge-limit, --splits) to this struct.
//
// t_static     a vertex is static when its displacement norm is below it (input units)
// t_transf     largest residual tolerated for a point of a rigid or stretched cluster
//              (input units); the paper's T_transf
// error        E_T: the error that orders clusters while growing and decides whether a
//              cluster still holds at a later step (paper 4.3)
// neighbours   n of the extended cluster: the n nearest outside vertices (paper: 3)
// min_cluster  clusters under this fraction of the vertices are merged into the
//              neighbour whose motion fits them best (paper: 3 %)
// relax_rounds rounds of SequenceRelaxation after the last step (one pass over the frames
//              each; 0: the paper's per-step boundaries unchanged)
// merge_limit  after the relaxation, adjacent clusters whose motions composed over the
//              sequence differ by less than merge_limit x what the steps' errors add up to
//              are merged (SequenceMerge; the error of one step is step_error()), and a
//              cluster whose motion parted from its parent's by more than that bound before
//              the step that cut it is dated from there (SequenceDates); 0: neither
// splits       most whole-sequence splits after it (PartSplit: the new part that gains most,
//              cut from one cluster or from between two, when it gains more than the
//              cheapest merge of two clusters would lose); -1: while one pays; 0: none
// min_cluster_vertices(n)  min_cluster of n vertices, as a vertex count (rounded up)
// whole_sequence()  whether the whole-sequence stage runs: some relaxation, merge or split asked
// The command line takes t_static and t_transf as fractions of frame 0's bounding-box
// diagonal and resolves them; this struct always holds input units.
#pragma once
#include <cmath>
#include <cstddef>

#include "meshseq/fit/residuals.h"

namespace meshseq {

// The default merge_limit: merge where the motions never differ by more than the steps' errors
// could make (SequenceMerge's bound).
inline constexpr double kMergeLimit = 1.0;

struct Params {
  double t_static = 0.0;
  double t_transf = 0.0;
  ErrorType error = ErrorType::difference;
  int neighbours = 3;
  double min_cluster = 0.03;
  int relax_rounds = 2;
  double merge_limit = kMergeLimit;
  int splits = -1;

  // The RMS error of one step's displacement implied by t_static: for a registered sequence
  // t_static is the 95th percentile of |e| (ThresholdEstimator), and for a Gaussian e that is
  // 2.795 sigma per axis against an RMS of sqrt(3) sigma. (For a dynamic mesh t_static lies
  // further out, where one still vertex-step in N passes it, so this is larger than its
  // vertices' error and the merge bound more generous; but that noise averages out over a
  // cluster's fit, so only motions alike within a fraction of t_static merge.)
  double step_error() const { return t_static * std::sqrt(3.0) / 2.795; }

  bool whole_sequence() const { return relax_rounds > 0 || splits != 0 || merge_limit > 0.0; }

  std::size_t min_cluster_vertices(std::size_t n) const {
    return static_cast<std::size_t>(std::ceil(min_cluster * static_cast<double>(n)));
  }
};

}  // namespace meshseq
