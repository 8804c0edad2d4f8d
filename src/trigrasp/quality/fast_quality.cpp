// The fast evaluator's driver: where the search starts, its two stages (support_min_norm_point.h,
// expanding_polytope.h) turned into a QualityResult, and the fallback to the reference.
#include "trigrasp/quality/fast_quality.h"

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "trigrasp/check.h"
#include "trigrasp/error.h"
#include "trigrasp/quality/internal/expanding_polytope.h"
#include "trigrasp/quality/internal/fast_evaluation.h"
#include "trigrasp/quality/internal/fast_tolerances.h"
#include "trigrasp/quality/internal/reference_quality.h"
#include "trigrasp/quality/internal/support.h"
#include "trigrasp/quality/internal/support_min_norm_point.h"
#include "trigrasp/quality/internal/validate_input.h"

namespace trigrasp::internal {
namespace {

struct Start {
  Wrench direction = Wrench::UnitX();  // unit: the first support query
  double scale = 0.0;                  // the largest norm of a hull point (0: every wrench is 0)
};

// Wolfe's search starts in the direction away from the centroid: a good first point, and when
// the centroid is far outside, already a separating direction.
Start StartOf(const Wrenches& W, const QualityOptions& options) {
  Start start;
  Wrench centroid;
  if (options.metric == Metric::kLinf) {
    centroid.setZero();
    for (Eigen::Index g = 0; g < W.cols(); g += options.group_size) {
      centroid += W.middleCols(g, options.group_size).rowwise().mean();
      start.scale +=
          std::sqrt(W.middleCols(g, options.group_size).colwise().squaredNorm().maxCoeff());
    }
  } else {
    centroid = W.rowwise().mean();
    // The largest norm, with one square root (sqrt is monotone and correctly rounded, so this
    // is the same number as the largest of the norms).
    start.scale = std::sqrt(W.colwise().squaredNorm().maxCoeff());
  }
  const double length = centroid.norm();
  if (length > kZeroTol * start.scale) start.direction = -centroid / length;
  return start;
}

// The two stages: the minimum-norm point decides outside / lower-dimensional / inside, and inside
// the expanding polytope finds the nearest facet, whose vertices' columns go to *columns. *failed
// when a stage met a degeneracy it cannot resolve (q is then NaN, the reason in degeneracy).
template <class Support>
QualityResult Search(const Support& support, const Start& start, double cutoff,
                     std::array<int, 6>* columns, NearFacets* near, bool* failed) {
  using MinNormEnd = SupportMinNormResult::End;
  using PolytopeEnd = PolytopeResult::End;
  QualityResult result;
  result.evaluator = Evaluator::kFast;
  const auto below_cutoff = [&](double bound) {
    result.q = bound;
    result.below_cutoff = true;
  };
  const auto fail = [&](const char* why) {
    result.q = std::numeric_limits<double>::quiet_NaN();
    result.degeneracy = why;
    *failed = true;
  };
  const SupportMinNormResult nearest =
      SupportMinNormPoint(support, start.direction, start.scale, cutoff);
  result.iterations = nearest.queries;
  switch (nearest.end) {
    case MinNormEnd::kOutside:
      result.q = nearest.value;
      result.has_facet = true;
      result.facet_normal = nearest.direction;
      result.facet_offset = nearest.value;
      return result;
    case MinNormEnd::kBelowCutoff:
      below_cutoff(nearest.value);
      return result;
    case MinNormEnd::kLowerDimensional:
      result.q = 0.0;
      result.degeneracy = "lower-dimensional hull (rank < 6)";
      return result;
    case MinNormEnd::kFailed:
      fail(nearest.failure);
      return result;
    case MinNormEnd::kFullSimplex:
      break;
  }
  const PolytopeResult polytope =
      ExpandPolytope(support, nearest.simplex, start.scale, cutoff, near);
  result.iterations += polytope.queries;
  result.facets = polytope.facets;
  switch (polytope.end) {
    case PolytopeEnd::kNearestFacet:
      result.q = std::abs(polytope.offset) <= kZeroTol * start.scale ? 0.0 : polytope.offset;
      result.force_closure = result.q > 0.0;
      result.has_facet = true;
      result.facet_normal = polytope.normal;
      result.facet_offset = polytope.offset;
      *columns = polytope.columns;
      break;
    case PolytopeEnd::kBelowCutoff:
      below_cutoff(polytope.bound);
      break;
    case PolytopeEnd::kFailed:
      fail(polytope.failure);
      break;
  }
  return result;
}

}  // namespace

QualityResult FastQualityWithFacet(const Wrenches& W, const QualityOptions& options,
                                   std::array<int, 6>* facet_columns, NearFacets* near) {
  TRIGRASP_CHECK(W.cols() > 0 && (options.metric != Metric::kLinf ||
                                  (options.group_size >= 1 && W.cols() % options.group_size == 0)),
                 "FastQualityWithFacet needs input that ValidateQualityInput accepts");
  std::array<int, 6> columns = {-1, -1, -1, -1, -1, -1};
  if (near != nullptr) {
    near->normals.clear();
    near->offsets.clear();
  }
  const Start start = StartOf(W, options);
  if (start.scale == 0.0) {
    // Every wrench is zero: a single point at the origin, a lower-dimensional hull containing it.
    QualityResult result;
    result.q = 0.0;
    result.evaluator = Evaluator::kFast;
    result.degeneracy = "lower-dimensional hull (rank 0)";
    if (facet_columns != nullptr) *facet_columns = columns;
    return result;
  }
  const auto search = [&](const Start& from, bool* failed) {
    return options.metric == Metric::kLinf
               ? Search(LinfSupport{W, options.group_size}, from, options.cutoff, &columns, near,
                        failed)
               : Search(L1Support{W}, from, options.cutoff, &columns, near, failed);
  };
  bool failed = false;
  QualityResult result = search(start, &failed);
  if (!failed) {
    if (facet_columns != nullptr) *facet_columns = columns;
    return result;
  }
  // The degeneracies the search meets are where rounding decides a combinatorial question along
  // its path, not properties of the hull: the same search from another first direction takes
  // another path and usually answers, exactly as any search does. The 12 coordinate directions
  // +e_0, -e_0, ..., -e_5 are tried in turn, before the reference.
  int queries = result.iterations;
  int facets = result.facets;
  for (int k = 0; k < 12; ++k) {
    Start from = start;
    from.direction = Wrench::Unit(k / 2) * (k % 2 == 0 ? 1.0 : -1.0);
    failed = false;
    QualityResult again = search(from, &failed);
    queries += again.iterations;
    facets += again.facets;
    if (failed) continue;
    again.iterations = queries;
    again.facets = facets;
    again.fallback = QualityFallback::kRestarted;
    again.degeneracy = std::string("fast evaluator restarted from ") + (k % 2 == 0 ? "+" : "-") +
                       "e" + std::to_string(k / 2) + " (" + result.degeneracy + ")" +
                       (again.degeneracy.empty() ? "" : "; " + again.degeneracy);
    if (facet_columns != nullptr) *facet_columns = columns;
    return again;
  }
  result.iterations = queries;
  // The reference answered: there is no polytope facet to follow.
  if (facet_columns != nullptr) facet_columns->fill(-1);
  if (near != nullptr) {
    near->normals.clear();
    near->offsets.clear();
  }
  // The reference answers exactly; the cutoff is not used there, so the result is the same with
  // and without one.
  QualityResult exact;
  try {
    exact = ReferenceQuality(W, options);
  } catch (const InputError& refused) {
    throw InputError("the fast evaluator met a degeneracy on every path (" + result.degeneracy +
                     ") and its qhull fallback refuses: " + refused.what());
  }
  exact.fallback = QualityFallback::kQhull;
  exact.degeneracy = "fast evaluator fell back to qhull (" + result.degeneracy + ")" +
                     (exact.degeneracy.empty() ? "" : "; " + exact.degeneracy);
  exact.iterations += result.iterations;
  return exact;
}

}  // namespace trigrasp::internal

namespace trigrasp {

QualityResult FastQuality(const Wrenches& W, const QualityOptions& options) {
  internal::ValidateQualityInput(W, options);
  const internal::UnitScaled unit(W);
  return unit.Restore(
      internal::FastQualityWithFacet(unit.wrenches(), unit.Scale(options), nullptr));
}

}  // namespace trigrasp
