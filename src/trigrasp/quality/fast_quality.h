#pragma once

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp {

// The exact fast evaluator of Q (Evaluator::kFast), working on the support function of the hull,
//   h(u) = max_i u . w_i                         (Metric::kL1)
//   h(u) = sum_c max_{j in contact c} u . w_cj    (Metric::kLinf, the Minkowski sum of the cones,
//                                                  never enumerated),
// since Q = min over unit u of h(u) in every case of the definition (inside, outside, boundary,
// lower-dimensional). Outside the hull, Wolfe's minimum-norm-point algorithm driven by support
// queries gives -dist(0, hull); inside, an expanding polytope grows from the final simplex
// towards the facet nearest the origin, with the facet offsets as lower bounds and h as upper
// bounds, and stops when both agree. The facet and cutoff conventions are those of quality.h.
// If a stage meets a degeneracy it cannot resolve (rare; counted by the benchmark), the search
// starts again from each coordinate direction in turn, and the first path that answers gives the
// result: fallback is then QualityFallback::kRestarted and degeneracy says what was met and where
// it restarted ("fast evaluator restarted from -e2 (...)"). If every path meets one, the
// reference evaluator answers: fallback is then QualityFallback::kQhull, evaluator kQhull, and
// degeneracy says what was met ("fast evaluator fell back to qhull (...)").
//   W        6 by N wrenches (for kLinf: N / options.group_size contacts, consecutive columns)
//   options  metric, group_size and cutoff; the evaluator field is ignored
// Throws InputError, in the words of EvaluateQuality (quality.h), for N = 0, a non-finite entry,
// or (kLinf) group_size < 1 or N not a multiple of it. The Minkowski sum is not enumerated, so
// max_linf_points does not apply, except to a kLinf fallback: the reference enumerates and
// refuses more points than that (as it refuses more than max_hull_points for kL1), and the
// InputError then says "the fast evaluator met a degeneracy on every path (WHAT) and its qhull
// fallback refuses: " and the reference's words.
QualityResult FastQuality(const Wrenches& W, const QualityOptions& options = {});

}  // namespace trigrasp
