#include "trigrasp/grasp_quality.h"

namespace trigrasp {

QualityOptions GraspQualityOptions(const GraspModel& model, Metric metric, Evaluator evaluator) {
  QualityOptions options;
  options.metric = metric;
  options.evaluator = evaluator;
  options.group_size = model.cone_edges;
  return options;
}

QualityResult GraspQuality(const std::vector<Contact>& contacts, const GraspModel& model,
                           Metric metric, Evaluator evaluator) {
  return EvaluateQuality(ContactWrenches(contacts, model),
                         GraspQualityOptions(model, metric, evaluator));
}

}  // namespace trigrasp
