#pragma once

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::internal {

// The planner's public boundary check, done once per PlanGrasp or SampleGrasps call: throws
// InputError with the text of model.IsValid(), options.IsValid(), or that the surface (of
// num_elements elements) is empty.
// Everything below it trusts its input.
void ValidatePlanInput(int num_elements, const GraspModel& model, const PlannerOptions& options);

}  // namespace trigrasp::internal
