#pragma once

// When the planner polishes (PlannerOptions::polish, PolishOptions::best_restarts and
// screen_steps): the polish of one restart's walk, and its schedule over the restarts, apart from
// Algorithm 1's own walk (plan_grasp.cpp, restart.cpp). docs/design.md, "The polish", says why
// the screen ranks the walks. Internal to the planner.

#include <vector>

#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/internal/grasp_rules.h"
#include "trigrasp/planner/internal/restart.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::internal {

// PlannerOptions::polish: PolishGrasp from the end of the finished restart *out (its contacts
// under `rules`), keeping its grasp if Q rose; out's contacts, q, paths, accepted_q, curve,
// triangles_visited and counts follow, and polished and polish say how it went. Restart::Walk
// calls it as its walk ends; with PolishOptions::best_restarts the planner calls it once every walk
// has ended. Called again on a polished restart (PolishOptions::screen_steps), the polish goes on
// from where the first ended, and `polish` counts both. `allotment`: the evaluations this polish
// may make under PlannerOptions::max_evaluations (PolishOptions::max_evaluations; -1: no bound);
// out->evaluation_budget becomes what it had made and the allotment. The polish does not start past
// the deadline or with fewer than kMinPolishEvaluations allotted.
void PolishRestart(const GraspSurface& surface, const GraspModel& model,
                   const PlannerOptions& options, const GraspRules<SurfacePoint>& rules,
                   RestartResult* out, const RestartBounds& bounds = {}, long allotment = -1);

// PolishOptions::best_restarts: once every walk has ended, the polish of the best_restarts restarts
// whose walks ended highest (ties: the earlier restart), on the threads; with screen_steps, every
// restart's screen first, and the best_restarts highest after it go on (a screen whose ascent
// converged within its steps, and will not hop, has nothing to go on with). Each polish depends on
// its restart alone, so the result is the same for any number of threads. Under
// PlannerOptions::max_evaluations, `left` is what the K phase and the walks left of the bound:
// each stage (the screens, then the polishes that go on) shares what is left of it when the stage
// begins equally among its restarts, in the stage's order (the first ones the remainder); -1: no
// bound.
void PolishBestWalks(const GraspSurface& surface, const GraspModel& model,
                     const PlannerOptions& options, const GraspRules<SurfacePoint>& rules,
                     const RestartBounds& bounds, long left, int threads,
                     std::vector<RestartResult>* restarts);

}  // namespace trigrasp::internal
