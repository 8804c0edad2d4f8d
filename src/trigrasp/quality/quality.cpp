#include "trigrasp/quality/quality.h"

#include <cstdio>
#include <string>

#include "trigrasp/error.h"
#include "trigrasp/quality/internal/fast_evaluation.h"
#include "trigrasp/quality/internal/reference_quality.h"
#include "trigrasp/quality/internal/validate_input.h"

namespace trigrasp {

const char* EvaluatorName(Evaluator evaluator) {
  switch (evaluator) {
    case Evaluator::kFast:
      return "fast";
    case Evaluator::kQhull:
      return "qhull";
  }
  return "?";
}

Evaluator ParseEvaluator(const std::string& name) {
  if (name == "fast") return Evaluator::kFast;
  if (name == "qhull") return Evaluator::kQhull;
  throw InputError("unknown evaluator '" + name + "' (expected fast or qhull)");
}

std::string QualityResult::BriefReport() const {
  const auto count = [](int n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
  };
  char number[32];
  std::snprintf(number, sizeof number, "%.6g", q);
  std::string text = below_cutoff    ? std::string("q <= ") + number + " (below the cutoff)"
                     : force_closure ? std::string("q ") + number + " (force closure)"
                                     : std::string("q ") + number + " (not in force closure)";
  text += std::string(", ") + EvaluatorName(evaluator);
  if (fallback == QualityFallback::kQhull) {
    text += " (fallback), " + std::to_string(iterations) + " support queries and qhull attempts";
  } else if (fallback == QualityFallback::kRestarted) {
    text += " (restarted), " + count(iterations, "support query", "support queries");
  } else if (evaluator == Evaluator::kFast) {
    text += ", " + count(iterations, "support query", "support queries");
  } else {
    text += ", " + count(iterations, "qhull attempt", "qhull attempts");
  }
  text += ", " + count(facets, "facet", "facets");
  if (!degeneracy.empty()) text += "; " + degeneracy;
  return text;
}

QualityResult EvaluateQuality(const Wrenches& W, const QualityOptions& options) {
  internal::ValidateQualityInput(W, options);
  const internal::UnitScaled unit(W);
  // The fast evaluator handles kLinf itself, through the support function of the sum.
  if (options.evaluator == Evaluator::kFast) {
    return unit.Restore(
        internal::FastQualityWithFacet(unit.wrenches(), unit.Scale(options), nullptr));
  }
  return unit.Restore(internal::ReferenceQuality(unit.wrenches(), unit.Scale(options)));
}

}  // namespace trigrasp
