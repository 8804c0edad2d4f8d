#pragma once

// The fast evaluator's first stage (fast_quality.h): Wolfe's minimum-norm point of a hull known
// only through its support function, and, when the origin is inside, the completion of Wolfe's
// final simplex to a full-dimensional one for the expanding polytope (expanding_polytope.h).
// min_norm_point.h is a second, independent implementation of Wolfe's algorithm on explicit
// points, kept as the tests' oracle for this one. Internal: no input checks.

#include <Eigen/Core>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/internal/support.h"

namespace trigrasp::internal {

// Up to 7 support points, 6 by k (k <= 7), held on the stack.
using SupportSimplex = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 7>;

struct SupportMinNormResult {
  enum class End {
    kOutside,           // the origin is outside: value = -dist(0, hull), direction = -x*/|x*|
    kBelowCutoff,       // a support value proved Q < cutoff: value is that upper bound
    kLowerDimensional,  // the hull is flat in some direction and holds the origin: Q = 0
    kFullSimplex,       // simplex: 7 affinely independent support points around the origin
    kFailed,            // a degeneracy this search cannot resolve; failure says which
  };
  End end = End::kFailed;
  double value = 0.0;
  Wrench direction = Wrench::Zero();
  SupportSimplex simplex;
  int queries = 0;  // support queries made
  const char* failure = "";
};

// Wolfe's algorithm (1976) driven by support queries: an active set ("corral") of at most 7
// support points; each major step queries the support in -x/|x| for the current nearest point x,
// each minor step moves to the minimiser of the corral's affine hull (least squares by pivoted
// Gram-Schmidt), or to the simplex boundary when that leaves the corral's simplex.
//   support          L1Support or LinfSupport (support.h), h(u) and its maximiser
//   start_direction  unit, the first query
//   scale            > 0, the largest norm of a hull point; the tolerances are relative to it
//   cutoff           end with kBelowCutoff as soon as a support value proves Q < cutoff
template <class Support>
SupportMinNormResult SupportMinNormPoint(const Support& support, const Wrench& start_direction,
                                         double scale, double cutoff);

extern template SupportMinNormResult SupportMinNormPoint(const L1Support&, const Wrench&, double,
                                                         double);
extern template SupportMinNormResult SupportMinNormPoint(const LinfSupport&, const Wrench&, double,
                                                         double);

}  // namespace trigrasp::internal
