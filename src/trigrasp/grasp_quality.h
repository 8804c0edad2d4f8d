#pragma once

#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp {

// The quality options of a grasp under `model`: the metric and evaluator as given, and one group
// of model.cone_edges wrench columns per contact (how kLinf finds the contacts in W).
QualityOptions GraspQualityOptions(const GraspModel& model, Metric metric, Evaluator evaluator);

// Q of the contacts' wrenches under `model` (ContactWrenches, then EvaluateQuality with
// GraspQualityOptions). Throws InputError as those two do.
QualityResult GraspQuality(const std::vector<Contact>& contacts, const GraspModel& model,
                           Metric metric, Evaluator evaluator);

}  // namespace trigrasp
