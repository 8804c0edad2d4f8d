#pragma once

// What the planner asks of the quality module beyond Q: the support function of the hull a metric
// uses, and Q with the hull's facets near the nearest one. A shared internal of the library
// (src/trigrasp/internal/): the quality module implements it (quality/internal/hull_facets.cpp)
// on its unchecked evaluator. Neither function checks its input: the caller has validated the
// grasp model once and builds the wrenches itself.

#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::internal {

// h(u) = max over the metric's hull of u . w; for every unit u, Q(W) <= h(u) (docs/design.md,
// "Pruning: an exact upper bound"). W non-empty and, for kLinf, whole groups of group_size
// columns.
double HullSupport(const Wrenches& W, const Wrench& u, Metric metric, int group_size);

// The hull's facets near its nearest one, nearest first, the nearest itself first.
struct FacetsNearNearest {
  std::vector<Wrench> normals;  // unit, outward
  std::vector<double> offsets;  // in the units of W
};

// Q of W by the fast evaluator, on W scaled by a power of two into the evaluator's range and
// scaled back (exact). W as ValidateQualityInput accepts it (the caller guarantees it). With
// width > 0, *near gets the facets whose offsets are within width of the nearest one's, at most
// max_count of them (empty outside force closure); Q is the same with and without. Throws
// InputError when the evaluator's fallback refuses W (under kLinf, a Minkowski sum beyond
// QualityOptions::max_linf_points).
QualityResult QualityWithFacetsNear(const Wrenches& W, const QualityOptions& options, double width,
                                    int max_count, FacetsNearNearest* near);

}  // namespace trigrasp::internal
