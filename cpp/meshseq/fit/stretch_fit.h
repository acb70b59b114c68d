// fit_stretch: best uniaxial stretch y = R (I + (s-1) a a^T)(x - mx) + my.
//
// Input   S  FitSums of the pairs (x_k -> y_k)
// Output  Motion of kind stretch: R (rotation), s (stretch factor), a (unit axis),
//         L = R (I + (s-1) a a^T), b.
// Method: least-squares affine map regularised towards Horn's rotation (so planar or
// tiny sets stay well posed), polar decomposition A = R P, the eigen-direction of P
// farthest from 1 as the axis, then alternating refinement of R (Horn on the stretched
// points) and s (closed form). With fewer than 4 pairs the result is the rigid fit
// (s = 1): a stretch is not identifiable there.
#pragma once
#include "meshseq/fit/fit_sums.h"
#include "meshseq/fit/motion.h"

namespace meshseq {

Motion fit_stretch(const FitSums& S);

}  // namespace meshseq
