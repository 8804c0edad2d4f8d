#pragma once

// The fast evaluator without input checks, for callers inside the library that have validated
// their input once (EvaluateQuality) or build it themselves (the planner, thousands of times per
// episode). Defined in fast_quality.cpp, next to the public FastQuality.

#include <array>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/internal/expanding_polytope.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::internal {

// FastQuality (fast_quality.h) without validation: the caller guarantees what
// ValidateQualityInput (validate_input.h) checks, i.e. N > 0, finite entries and, for kLinf,
// whole groups of group_size >= 1 columns. The cheap structural part (N, group_size) is still an
// invariant check that aborts (TRIGRASP_CHECK); non-finite entries are not looked for.
//   facet_columns  when not null: the columns of W at the six vertices of the nearest facet
//                  (kL1, interior case), so a caller can follow that facet when some wrenches
//                  move; -1 each when unknown (kLinf, outside, lower-dimensional, below the
//                  cutoff, or answered by the fallback).
//   near           when not null: the hull's facets near the nearest one (NearFacets,
//                  expanding_polytope.h; near->width in the units of W) in the interior case,
//                  empty otherwise. Q is the same with and without.
QualityResult FastQualityWithFacet(const Wrenches& W, const QualityOptions& options,
                                   std::array<int, 6>* facet_columns, NearFacets* near = nullptr);

}  // namespace trigrasp::internal
