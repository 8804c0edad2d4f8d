#pragma once

// The one check of a quality evaluation's input, in the library's words, made once per public
// call (EvaluateQuality, FastQuality, QhullQuality) before the unchecked evaluators run.

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::internal {

// Throws InputError when
//   W has no columns                       "no wrenches (N = 0)"
//   an entry of W is NaN or infinite       "wrench I entry K is not finite" (the first one)
//   kLinf and group_size < 1               "group_size must be at least 1, got G"
//   kLinf and N % group_size != 0          "the L-infinity metric needs whole contacts: N wrenches
//                                           are not a multiple of group_size G"
// The finiteness test has no branch per entry (the planner evaluates thousands of grasps per
// episode); only a failed test looks for the entry to name. max_linf_points is checked where the
// Minkowski sum is enumerated (ReferenceQuality), the one place that needs it.
void ValidateQualityInput(const Wrenches& W, const QualityOptions& options);

}  // namespace trigrasp::internal
