#include "trigrasp/planner/internal/restart.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#include "trigrasp/check.h"
#include "trigrasp/planner/internal/polish_schedule.h"
#include "trigrasp/planner/internal/random_grasp.h"

namespace trigrasp::internal {

template <typename Location>
Restart<Location>::Restart(const BasicGraspSurface<Location>& surface, const GraspModel& model,
                           const PlannerOptions& options, const GraspRules<Location>& rules,
                           std::vector<Location> start, Rng& rng, BasicRestartResult<Location>* out,
                           RestartBounds bounds)
    : surface_(surface),
      model_(model),
      options_(options),
      rules_(rules),
      evaluator_(surface, model, options),
      grasp_(std::move(start)),
      visited_(options.fingers),
      rng_(rng),
      out_(out),
      bounds_(bounds) {}

template <typename Location>
bool Restart<Location>::OutOfBounds() {
  if (stop_) return true;
  if (walk_budget_ >= 0 && tally_.evaluations >= walk_budget_) {
    stop_ = RestartTermination::kEvaluationLimit;
  } else if (bounds_.Past()) {
    stop_ = RestartTermination::kTimeLimit;
  }
  return stop_.has_value();
}

template <typename Location>
void Restart<Location>::Walk(StepState* episode) {
  const int n = options_.fingers;
  out_->evaluation_budget = bounds_.evaluations;
  // The start search's evaluations are out_'s already; the walk has the rest of the share.
  if (bounds_.evaluations > 0) walk_budget_ = std::max(0L, bounds_.evaluations - out_->evaluations);
  double value = evaluator_.SetGrasp(grasp_);  // exact, also when the safeguard took a pruned draw
  out_->start = grasp_;
  out_->start_q = value;
  out_->accepted_q.push_back(value);
  out_->paths.assign(n, {});
  for (int i = 0; i < n; ++i) {
    visited_[i].insert(ElementOf(grasp_[i]));
    out_->paths[i].push_back(grasp_[i]);
  }

  // Best starts at the starting grasp's Q (the pseudo-code's -infinity would make the first step
  // update S (v - b) / |v| infinite), S at initial_step: in every restart, or (StepScope::kEpisode)
  // in the first, the later ones going on with the values the one before left.
  const bool carried = episode != nullptr && episode->set;
  double best = carried ? episode->best : value;
  double step = carried ? episode->step : options_.initial_step;
  for (;;) {
    ++out_->rounds;
    int improved = 0;
    bool some_finger_failed = false;
    for (const int finger : RoundOrder(options_.paper.finger_order, n, rng_)) {
      value = Improve(finger, step, value);
      if (value > best + options_.min_improvement) {
        step = std::min(options_.max_step, step * (value - best) / std::abs(value));
        best = value;
        ++improved;
      } else {
        some_finger_failed = true;
      }
      if (stop_) break;
    }
    out_->improved_fingers.push_back(improved);
    if (stop_) {
      out_->termination = *stop_;
      break;
    }
    const bool converged =
        options_.paper.convergence == Convergence::kLiteral ? some_finger_failed : improved == 0;
    if (converged) {
      out_->termination = RestartTermination::kNoImprovement;
      break;
    }
    if (step < options_.min_step) {
      out_->termination = RestartTermination::kStepBelowMinimum;
      break;
    }
  }
  if (episode != nullptr) *episode = StepState{true, best, step};
  out_->walk_q = value;
  tally_.AddTo(out_);
  out_->final_step = step;
  out_->contacts = grasp_;
  out_->q = value;
  out_->triangles_visited.resize(n);
  for (int i = 0; i < n; ++i) out_->triangles_visited[i] = static_cast<int>(visited_[i].size());
  if (options_.polish && options_.polish_options.best_restarts == 0) {
    if constexpr (std::is_same_v<Location, SurfacePoint>) {
      // What the walk left of its share, and the share set aside for the polish.
      const long allotment =
          bounds_.evaluations > 0 ? bounds_.evaluations + bounds_.polish - out_->evaluations : -1;
      PolishRestart(surface_, model_, options_, rules_, out_, bounds_, allotment);
    } else {
      TRIGRASP_CHECK(false, "polish on a point cloud passed validation");
    }
  }
}

template class Restart<SurfacePoint>;
template class Restart<CloudPoint>;

}  // namespace trigrasp::internal
