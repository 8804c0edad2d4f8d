#include "trigrasp/quality/fast_quality.h"

#include <cmath>
#include <limits>
#include <string>

#include "trigrasp/error.h"
#include "trigrasp/quality/internal/expanding_polytope.h"
#include "trigrasp/quality/internal/fast_tolerances.h"
#include "trigrasp/quality/internal/support.h"
#include "trigrasp/quality/internal/support_min_norm_point.h"

namespace trigrasp {
namespace {

using internal::kZeroTol;
using internal::L1Support;
using internal::LinfSupport;

// 0 x is 0 unless x is infinite or NaN; unlike allFinite() this has no branch per entry.
bool AllFinite(const Wrenches& W) { return (W.array() * 0.0).sum() == 0.0; }

// The two stages: the minimum-norm point decides outside / lower-dimensional / inside, and when
// inside, the expanding polytope finds the nearest facet. *failed when either met a degeneracy it
// cannot resolve (the result then has q = NaN and the reason in degeneracy).
template <class Support>
QualityResult Search(const Support& support, const Wrench& start, double scale, double cutoff,
                     bool* failed) {
  using MinNormEnd = internal::SupportMinNormResult::End;
  using PolytopeEnd = internal::PolytopeResult::End;
  QualityResult result;
  result.evaluator = Evaluator::kFast;
  *failed = false;
  const auto below_cutoff = [&](double bound) {
    result.q = bound;
    result.below_cutoff = true;
  };
  const auto fail = [&](const char* why) {
    result.q = std::numeric_limits<double>::quiet_NaN();
    result.degeneracy = why;
    *failed = true;
  };
  const internal::SupportMinNormResult nearest =
      internal::SupportMinNormPoint(support, start, scale, cutoff);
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
  const internal::PolytopeResult polytope =
      internal::ExpandPolytope(support, nearest.simplex, scale, cutoff);
  result.iterations += polytope.queries;
  result.facets = polytope.facets;
  switch (polytope.end) {
    case PolytopeEnd::kNearestFacet:
      result.q = std::abs(polytope.offset) <= kZeroTol * scale ? 0.0 : polytope.offset;
      result.force_closure = result.q > 0.0;
      result.has_facet = true;
      result.facet_normal = polytope.normal;
      result.facet_offset = polytope.offset;
      result.facet_columns = polytope.columns;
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

void CheckInput(const Wrenches& W, const QualityOptions& options) {
  if (W.cols() == 0) throw InputError("quality: no wrenches (6 by 0)");
  if (!AllFinite(W)) throw InputError("quality: wrenches have a non-finite entry");
  if (options.metric == Metric::kLinf) {
    if (options.group_size < 1) {
      throw InputError("quality: group_size " + std::to_string(options.group_size) +
                       " is not positive");
    }
    if (W.cols() % options.group_size != 0) {
      throw InputError("quality: " + std::to_string(W.cols()) +
                       " wrenches are not a multiple of group_size " +
                       std::to_string(options.group_size));
    }
  }
}

}  // namespace

QualityResult FastQuality(const Wrenches& W, const QualityOptions& options) {
  CheckInput(W, options);
  // Start Wolfe's search in the direction away from the centroid: a good first point, and when
  // the centroid is far outside, already a separating direction.
  Wrench centroid;
  double scale = 0.0;
  if (options.metric == Metric::kLinf) {
    centroid.setZero();
    for (Eigen::Index g = 0; g < W.cols(); g += options.group_size) {
      centroid += W.middleCols(g, options.group_size).rowwise().mean();
      scale += std::sqrt(W.middleCols(g, options.group_size).colwise().squaredNorm().maxCoeff());
    }
  } else {
    centroid = W.rowwise().mean();
    // The largest norm, with one square root (sqrt is monotone and correctly rounded, so this
    // is the same number as the largest of the norms).
    scale = std::sqrt(W.colwise().squaredNorm().maxCoeff());
  }
  if (scale == 0.0) {
    // Every wrench is zero: a single point at the origin, a lower-dimensional hull containing it.
    QualityResult result;
    result.q = 0.0;
    result.evaluator = Evaluator::kFast;
    result.degeneracy = "lower-dimensional hull (rank 0)";
    return result;
  }
  const double length = centroid.norm();
  const Wrench start = length > kZeroTol * scale ? Wrench(-centroid / length) : Wrench::UnitX();
  const double cutoff = options.cutoff;
  bool failed = false;
  const QualityResult result =
      options.metric == Metric::kLinf
          ? Search(LinfSupport{W, options.group_size}, start, scale, cutoff, &failed)
          : Search(L1Support{W}, start, scale, cutoff, &failed);
  if (!failed) return result;
  // The reference answers exactly; the cutoff is not used there, so the result is the same with
  // and without one.
  QualityOptions reference = options;
  reference.evaluator = Evaluator::kQhull;
  QualityResult exact = EvaluateQuality(W, reference);
  exact.degeneracy = "fast evaluator fell back to qhull (" + result.degeneracy + ")" +
                     (exact.degeneracy.empty() ? "" : "; " + exact.degeneracy);
  exact.iterations += result.iterations;
  return exact;
}

}  // namespace trigrasp
