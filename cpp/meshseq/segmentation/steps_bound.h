// over_steps_bound: the bound of the whole-sequence merges (SequenceMerge) and dates
// (SequenceDates) on how far two clusters' motions may differ by the registration's or the
// noise's error alone.
//
// Each of the two motions is fitted to its own cluster's vertices and takes up at most their
// error, so one step's difference is at most sqrt 2 x `error` RMS (`error`: the RMS error of one
// step's displacement, input units, > 0); over `steps` independent steps composed, the errors
// add up as a random walk, sqrt(steps) times that.
// Returns `rms` (an RMS difference of the two motions over some vertices) over that bound:
// error x sqrt(2 steps). Over the merge limit, the motions part.
#pragma once
#include <cmath>

namespace meshseq {

inline double over_steps_bound(double rms, double error, double steps) {
  return rms / (error * std::sqrt(2.0 * steps));
}

}  // namespace meshseq
