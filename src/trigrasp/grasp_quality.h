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

// The smallest friction coefficient at which the contacts are in force closure (Q > 0) under
// `model` with its mu replaced (cone edges, torques and contact type kept): the score
// GraspNet-1Billion labels grasps with. Force closure can only grow with mu (each cone's edge
// points, n + mu t_j, hold those of every smaller mu in their hull), so a bisection on
// [0, max_mu] with the exact evaluator finds it: the upper end of a bracket at most `tolerance`
// wide; 0 when the grasp is in force closure without friction, +infinity when it is not at
// max_mu. Throws InputError as GraspQuality does, and for max_mu outside (0, kMaxMu] or a
// tolerance that is not positive.
double MinimumFriction(const std::vector<Contact>& contacts, const GraspModel& model, Metric metric,
                       Evaluator evaluator, double max_mu = 10.0, double tolerance = 1e-4);

}  // namespace trigrasp
