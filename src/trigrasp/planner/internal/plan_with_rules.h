#pragma once

// Algorithm 1 and the random sampler under rules a grasp must obey (grasp_rules.h): what
// PlanGrasp and SampleGrasps run with the rules of PlannerOptions::max_span and
// fingertip_radius, and the parallel-jaw planner with a jaw's. Internal to the planner.

#include <cmath>
#include <type_traits>

#include "trigrasp/error.h"
#include "trigrasp/planner/internal/fingertip_rules.h"
#include "trigrasp/planner/internal/grasp_rules.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::internal {

// PlanGrasp with these rules in place of those of options.max_span and fingertip_radius. `rules`
// must outlive the call and may be used from several threads at once (its methods are const and
// keep no state).
template <typename Location>
BasicPlanResult<Location> PlanWithRules(const BasicGraspSurface<Location>& surface,
                                        const GraspModel& model, const PlannerOptions& options,
                                        const GraspRules<Location>& rules);

// Calls run(rules) with the rules PlannerOptions sets: a hand's reach (max_span) or none, and on
// a mesh a fingertip's size (fingertip_radius, fingertip_rules.h) with either. A fingertip radius
// on a surface that is not a mesh (a cloud) is an InputError naming the option.
template <typename Location, typename Run>
auto WithOptionRules(const BasicGraspSurface<Location>& surface, const PlannerOptions& options,
                     Run run) {
  const bool reach = !std::isinf(options.max_span) && options.max_span > 0.0;
  const auto with_fingertip = [&](const GraspRules<Location>& inner) {
    if (!(options.fingertip_radius > 0.0)) return run(inner);
    if constexpr (std::is_same_v<Location, SurfacePoint>) {
      if (surface.triangle_mesh() != nullptr) {
        const FingertipReach fingertip(*surface.triangle_mesh(), options.fingertip_radius);
        return run(FingertipRules(inner, surface, fingertip));
      }
    }
    throw InputError("fingertip_radius: for a surface with a mesh (a cloud's points have none)");
  };
  if (reach) return with_fingertip(SpanRules<Location>(surface, options.max_span));
  return with_fingertip(FreeRules<Location>());
}

}  // namespace trigrasp::internal
