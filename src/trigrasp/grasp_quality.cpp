#include "trigrasp/grasp_quality.h"

#include <cmath>
#include <limits>
#include <string>

#include "trigrasp/error.h"
#include "trigrasp/format_number.h"
#include "trigrasp/grasp/friction_cone.h"

namespace trigrasp {

QualityOptions GraspQualityOptions(const GraspModel& model, Metric metric, Evaluator evaluator) {
  QualityOptions options;
  options.metric = metric;
  options.evaluator = evaluator;
  options.group_size = model.wrenches_per_contact();
  return options;
}

QualityResult GraspQuality(const std::vector<Contact>& contacts, const GraspModel& model,
                           Metric metric, Evaluator evaluator) {
  return EvaluateQuality(ContactWrenches(contacts, model),
                         GraspQualityOptions(model, metric, evaluator));
}

double MinimumFriction(const std::vector<Contact>& contacts, const GraspModel& model, Metric metric,
                       Evaluator evaluator, double max_mu, double tolerance) {
  if (!(max_mu > 0.0 && max_mu <= kMaxMu)) {
    throw InputError("max_mu must be in (0, " + FormatShortest(kMaxMu) + "], got " +
                     FormatShortest(max_mu));
  }
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
    throw InputError("tolerance must be finite and > 0, got " + FormatShortest(tolerance));
  }
  GraspModel at = model;
  QualityOptions options = GraspQualityOptions(model, metric, evaluator);
  options.cutoff = 0.0;  // only the sign matters: an evaluation may stop once Q < 0 is proved
  const auto closes = [&](double mu) {
    at.mu = mu;
    return EvaluateQuality(ContactWrenches(contacts, at), options).q > 0.0;
  };
  if (closes(0.0)) return 0.0;
  if (!closes(max_mu)) return std::numeric_limits<double>::infinity();
  double lo = 0.0, hi = max_mu;  // lo does not close, hi does
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    (closes(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace trigrasp
