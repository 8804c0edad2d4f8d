#include "trigrasp/quality/quality.h"

#include <string>

#include "trigrasp/error.h"
#include "trigrasp/quality/internal/fast_evaluation.h"
#include "trigrasp/quality/internal/reference_quality.h"
#include "trigrasp/quality/internal/validate_input.h"

namespace trigrasp {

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
  internal::ValidateQualityInput(W, options);
  // The fast evaluator handles kLinf itself, through the support function of the sum.
  if (options.evaluator == Evaluator::kFast) {
    return internal::FastQualityWithFacet(W, options, nullptr);
  }
  return internal::ReferenceQuality(W, options);
}

}  // namespace trigrasp
