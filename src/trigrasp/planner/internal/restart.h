#pragma once

// One restart's walk from its start (Algorithm 1, lines 14-23, with Algorithm 2 for each finger).
// Internal to the planner.

#include <chrono>
#include <optional>
#include <set>
#include <vector>

#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/internal/grasp_evaluator.h"
#include "trigrasp/planner/internal/grasp_rules.h"
#include "trigrasp/planner/internal/tally.h"
#include "trigrasp/planner/planner.h"
#include "trigrasp/random.h"

namespace trigrasp::internal {

// S and Best of Algorithm 1 (lines 8-9), carried from one restart to the next under
// StepScope::kEpisode.
struct StepState {
  bool set = false;  // false before the first restart: it starts with S = initial_step
  double best = 0.0;
  double step = 0.0;
};

// The bounds of one restart (PlannerOptions::max_evaluations and time_limit).
struct RestartBounds {
  long evaluations = 0;  // the restart's share, its start search's included; 0: no bound
  // With a bound and the polish of every walk as it ends (PolishOptions::best_restarts 0): the
  // evaluations set aside for the restart's polish, beside what its walk leaves of its share.
  long polish = 0;
  std::optional<std::chrono::steady_clock::time_point> deadline;

  bool Past() const { return deadline && std::chrono::steady_clock::now() >= *deadline; }
};

// Owns everything a restart's walk changes: the grasp, the elements each finger visited, the
// tally of evaluations, the candidate scratch, the evaluator holding the current wrenches and the
// generator the walk draws from. Walk() is Algorithm 1's loop over rounds (restart.cpp); Improve()
// is Algorithm 2 for one finger (improve.cpp).
template <typename Location>
class Restart {
 public:
  // `rng` is the restart's generator as the start search left it; `out` already holds the
  // search's counts (draws, evaluations, curve) and gets the rest.
  // Candidates that break `rules` are not taken.
  Restart(const BasicGraspSurface<Location>& surface, const GraspModel& model,
          const PlannerOptions& options, const GraspRules<Location>& rules,
          std::vector<Location> start, Rng& rng, BasicRestartResult<Location>* out,
          RestartBounds bounds = {});

  // Algorithm 1, lines 14-23: rounds over the fingers until the restart ends (out->termination).
  // With `episode` null, S and Best start afresh (StepScope::kRestart); otherwise they start from
  // *episode when it is set and are written back to it at the end.
  void Walk(StepState* episode = nullptr);

 private:
  // Algorithm 2: moves `finger` while a candidate at step S beats `value`; returns the new value.
  double Improve(int finger, double step, double value);
  // Whether a bound ends the walk before its next evaluation (and which, in stop_).
  bool OutOfBounds();

  const BasicGraspSurface<Location>& surface_;
  const GraspModel& model_;
  const PlannerOptions& options_;
  const GraspRules<Location>& rules_;
  GraspEvaluator<Location> evaluator_;
  std::vector<Location> grasp_;
  std::vector<std::set<int>> visited_;  // per finger, the elements it has stood on
  Tally tally_;
  Rng& rng_;
  BasicRestartResult<Location>* out_;
  std::vector<Location> candidates_;  // scratch of Improve
  std::vector<int> order_;            // scratch of Improve
  std::vector<char> refused_;         // scratch of Improve: candidates the rules refused
  RestartBounds bounds_;
  long walk_budget_ = -1;  // evaluations the walk may make (-1: no bound)
  std::optional<RestartTermination> stop_;
};

}  // namespace trigrasp::internal
