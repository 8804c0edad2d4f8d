// The random-sampling baseline (paper Sec. V-A): the best of N uniform random grasps.
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "trigrasp/error.h"
#include "trigrasp/planner/internal/grasp_evaluator.h"
#include "trigrasp/planner/internal/grasp_rules.h"
#include "trigrasp/planner/internal/plan_with_rules.h"
#include "trigrasp/planner/internal/validate.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp {
namespace {

template <typename Location>
BasicSampleResult<Location> Sample(const BasicGraspSurface<Location>& surface,
                                   const GraspModel& model, const PlannerOptions& options,
                                   const internal::GraspRules<Location>& rules, long evaluations) {
  internal::ValidatePlanInput(surface.num_elements(), model, options);
  if (evaluations < 1) {
    throw InputError("evaluations must be at least 1, got " + std::to_string(evaluations));
  }
  const auto t0 = std::chrono::steady_clock::now();
  internal::GraspEvaluator<Location> evaluator(surface, model, options);
  Rng rng = StreamRng(options.seed, 0);  // the planner's K phase draws the same first grasps
  internal::Tally tally;
  BasicSampleResult<Location> result;
  double best = -std::numeric_limits<double>::infinity();
  std::vector<Location> grasp;
  for (long e = 0; e < evaluations; ++e) {
    if (!rules.Draw(surface, options.fingers, rng, &grasp)) {
      ++result.failed_draws;  // no grasp under the rules: a draw, not an evaluation
      continue;
    }
    // With pruning, a grasp proved below the best so far is not fully evaluated (NaN).
    const double q = evaluator.EvaluateGrasp(grasp, best, &tally);
    if (!std::isnan(q) && (result.contacts.empty() || q > best)) {
      best = q;
      result.contacts = std::move(grasp);
    }
    if (options.record_curve) result.curve.push_back(best);
  }
  result.q = best;
  result.force_closure = !result.contacts.empty() && best > 0.0;
  if (result.contacts.empty()) {
    result.termination = SampleTermination::kNoAdmissibleGrasp;
    result.message = "none of the " + std::to_string(evaluations) +
                     " random draws found a grasp with " + rules.Describe();
  } else if (result.failed_draws > 0) {
    result.message = std::to_string(result.failed_draws) + " of the " +
                     std::to_string(evaluations) + " draws found no grasp with " + rules.Describe();
  }
  result.evaluations = tally.evaluations;
  result.full_evaluations = tally.full;
  result.pruned_evaluations = tally.pruned;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

template <typename Location>
BasicSampleResult<Location> Sample(const BasicGraspSurface<Location>& surface,
                                   const GraspModel& model, const PlannerOptions& options,
                                   long evaluations) {
  return internal::WithOptionRules(surface, options, [&](const internal::GraspRules<Location>& r) {
    return Sample(surface, model, options, r, evaluations);
  });
}

}  // namespace

SampleResult SampleGrasps(const GraspSurface& surface, const GraspModel& model,
                          const PlannerOptions& options, long evaluations) {
  return Sample(surface, model, options, evaluations);
}

CloudSampleResult SampleGrasps(const CloudGraspSurface& surface, const GraspModel& model,
                               const PlannerOptions& options, long evaluations) {
  return Sample(surface, model, options, evaluations);
}

}  // namespace trigrasp
