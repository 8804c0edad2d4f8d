#include "trigrasp/quality/quality.h"

#include <cmath>
#include <string>
#include <vector>

#include "trigrasp/error.h"
#include "trigrasp/quality/qhull_quality.h"

#if __has_include("trigrasp/quality/fast_quality.h")
#include "trigrasp/quality/fast_quality.h"
#define TRIGRASP_HAVE_FAST_QUALITY 1
#else
#define TRIGRASP_HAVE_FAST_QUALITY 0
#endif

namespace trigrasp {
namespace {

void ValidateWrenches(const Wrenches& W, const QualityOptions& options) {
  if (W.cols() == 0) throw InputError("no wrenches (N = 0)");
  // A branch-free check first (0 x is 0 unless x is infinite or NaN): this runs for every grasp
  // the planner evaluates.
  if (!((W.array() * 0.0).sum() == 0.0)) {
    for (Eigen::Index i = 0; i < W.cols(); ++i) {
      for (int k = 0; k < 6; ++k) {
        if (!std::isfinite(W(k, i))) {
          throw InputError("wrench " + std::to_string(i) + " entry " + std::to_string(k) +
                           " is not finite");
        }
      }
    }
  }
  if (options.metric != Metric::kLinf) return;
  if (options.group_size < 1) {
    throw InputError("group size must be >= 1, got " + std::to_string(options.group_size));
  }
  if (W.cols() % options.group_size != 0) {
    throw InputError("the L-infinity metric needs whole contacts: " + std::to_string(W.cols()) +
                     " wrenches are not a multiple of the group size " +
                     std::to_string(options.group_size));
  }
}

// The Minkowski sum of the contacts' cones: every choice of one column per group, summed.
// Refuses (InputError) when there would be more than options.max_linf_points points.
Wrenches MinkowskiSum(const Wrenches& W, const QualityOptions& options) {
  const int m = options.group_size;
  const int n = static_cast<int>(W.cols() / m);
  long count = 1;
  bool too_many = false;
  for (int i = 0; i < n && !too_many; ++i) {
    if (count > options.max_linf_points / m) {
      too_many = true;
    } else {
      count *= m;
    }
  }
  if (too_many || count > options.max_linf_points) {
    throw InputError("the L-infinity metric would enumerate " + std::to_string(m) + "^" +
                     std::to_string(n) + " Minkowski points, more than the limit of " +
                     std::to_string(options.max_linf_points));
  }
  Wrenches sum(6, count);
  std::vector<int> choice(n, 0);
  for (long p = 0; p < count; ++p) {
    Wrench w = Wrench::Zero();
    for (int i = 0; i < n; ++i) w += W.col(static_cast<Eigen::Index>(i) * m + choice[i]);
    sum.col(p) = w;
    for (int i = n - 1; i >= 0; --i) {  // odometer: the last contact turns fastest
      if (++choice[i] < m) break;
      choice[i] = 0;
    }
  }
  return sum;
}

}  // namespace

const char* MetricName(Metric metric) {
  switch (metric) {
    case Metric::kL1:
      return "l1";
    case Metric::kLinf:
      return "linf";
  }
  return "?";
}

const char* EvaluatorName(Evaluator evaluator) {
  switch (evaluator) {
    case Evaluator::kFast:
      return "fast";
    case Evaluator::kQhull:
      return "qhull";
  }
  return "?";
}

Metric ParseMetric(const std::string& name) {
  if (name == "l1") return Metric::kL1;
  if (name == "linf") return Metric::kLinf;
  throw InputError("unknown metric '" + name + "' (expected l1 or linf)");
}

Evaluator ParseEvaluator(const std::string& name) {
  if (name == "fast") return Evaluator::kFast;
  if (name == "qhull") return Evaluator::kQhull;
  throw InputError("unknown evaluator '" + name + "' (expected fast or qhull)");
}

QualityResult EvaluateQuality(const Wrenches& W, const QualityOptions& options) {
  ValidateWrenches(W, options);
  if (options.evaluator == Evaluator::kFast) {
#if TRIGRASP_HAVE_FAST_QUALITY
    // The fast evaluator handles kLinf itself, through support functions of the sum.
    return FastQuality(W, options);
#else
    // Until the fast evaluator is built, kFast runs the reference; the result says kQhull.
#endif
  }
  if (options.metric == Metric::kLinf) return QhullQuality(MinkowskiSum(W, options), options);
  return QhullQuality(W, options);
}

}  // namespace trigrasp
