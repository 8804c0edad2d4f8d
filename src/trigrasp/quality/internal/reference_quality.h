#pragma once

// The qhull reference without input checks, for EvaluateQuality (which has validated its input)
// and for the fast evaluator's fallback. Defined in qhull_quality.cpp, next to the public
// QhullQuality.

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::internal {

// Q of W by the qhull reference for options.metric: QhullQuality on W itself (kL1) or on the
// enumerated Minkowski sum of the groups (kLinf). The caller guarantees what ValidateQualityInput
// checks. Throws InputError when kLinf would enumerate more than options.max_linf_points points:
// "the L-infinity metric would enumerate M^n Minkowski points, more than max_linf_points = L";
// std::runtime_error when every qhull attempt fails (as QhullQuality).
QualityResult ReferenceQuality(const Wrenches& W, const QualityOptions& options);

}  // namespace trigrasp::internal
