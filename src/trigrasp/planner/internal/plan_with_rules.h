#pragma once

// Algorithm 1 and the random sampler under rules a grasp must obey (grasp_rules.h): what
// PlanGrasp and SampleGrasps run with the rules of PlannerOptions::max_span, and the parallel-jaw
// planner with a jaw's. Internal to the planner.

#include "trigrasp/planner/internal/grasp_rules.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::internal {

// PlanGrasp with these rules in place of those of options.max_span. `rules` must outlive the call
// and may be used from several threads at once (its methods are const and keep no state).
template <typename Location>
BasicPlanResult<Location> PlanWithRules(const BasicGraspSurface<Location>& surface,
                                        const GraspModel& model, const PlannerOptions& options,
                                        const GraspRules<Location>& rules);

}  // namespace trigrasp::internal
