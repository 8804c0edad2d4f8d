#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "trigrasp/error.h"
#include "trigrasp/planner/internal/validate.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp {
namespace {

// At most `fingers` distinct fingers of 0 .. fingers-1.
bool IsFingerOrder(const std::vector<int>& order, int fingers) {
  if (static_cast<int>(order.size()) > fingers) return false;
  std::vector<bool> seen(fingers, false);
  for (const int i : order) {
    if (i < 0 || i >= fingers || seen[i]) return false;
    seen[i] = true;
  }
  return true;
}

std::string Join(const std::vector<int>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

}  // namespace

bool PlannerOptions::IsValid(std::string* error) const {
  std::string polish_error;
  std::ostringstream why;
  why.precision(17);
  if (fingers < 2)
    why << "fingers must be at least 2, got " << fingers;
  else if (K < 1)
    why << "K must be at least 1, got " << K;
  else if (restarts < 1)
    why << "restarts must be at least 1, got " << restarts;
  else if (!(initial_step > 0.0 && initial_step <= kMaxStep))
    why << "initial_step must be in (0, " << kMaxStep << "], got " << initial_step;
  else if (!(max_step >= initial_step && max_step <= kMaxStep))
    why << "max_step must be in [initial_step, " << kMaxStep << "], got " << max_step;
  else if (!(min_step >= 0.0 && min_step <= initial_step))
    why << "min_step must be in [0, initial_step = " << initial_step << "], got " << min_step;
  else if (!(min_improvement >= 0.0) || !std::isfinite(min_improvement))
    why << "min_improvement must be non-negative and finite, got " << min_improvement;
  else if (max_draws_per_restart < 1)
    why << "max_draws_per_restart must be at least 1, got " << max_draws_per_restart;
  else if (max_moves_per_improve < 1)
    why << "max_moves_per_improve must be at least 1, got " << max_moves_per_improve;
  else if (max_evaluations != 0 && max_evaluations < static_cast<long>(K) + restarts)
    why << "max_evaluations must be 0 (no bound) or at least K + restarts = " << K + restarts
        << " (the K phase is evaluated whole, then each restart evaluates its start), got "
        << max_evaluations;
  else if (!(time_limit >= 0.0) || std::isinf(time_limit))
    why << "time_limit must be finite and >= 0 seconds (0: no limit), got " << time_limit;
  else if (threads < 0)
    why << "threads must be non-negative, got " << threads;
  else if (!(max_span > 0.0))
    why << "max_span must be > 0 (infinity: no bound), got " << max_span;
  else if (!(fingertip_radius >= 0.0) || std::isinf(fingertip_radius))
    why << "fingertip_radius must be finite and >= 0 (0: a point fingertip), got "
        << fingertip_radius;
  else if (polish_options.best_restarts < 0)
    why << "polish_options.best_restarts must be non-negative (0: every restart), got "
        << polish_options.best_restarts;
  else if (polish_options.screen_steps < 0)
    why << "polish_options.screen_steps must be non-negative (0: rank by the walks' Q), got "
        << polish_options.screen_steps;
  else if (polish_options.screen_steps > 0 && polish_options.best_restarts == 0)
    why << "polish_options.screen_steps needs best_restarts > 0 (with every restart polished "
           "there is nothing to rank), got screen_steps "
        << polish_options.screen_steps;
  else if (polish && !polish_options.IsValid(&polish_error))
    why << "polish_options: " << polish_error;
  else if (!IsFingerOrder(paper.finger_order, fingers))
    why << "finger_order must hold distinct fingers of 0.." << fingers - 1 << ", got "
        << Join(paper.finger_order);
  else
    return true;
  if (error) *error = why.str();
  return false;
}

const char* PolishEffortName(PolishEffort e) {
  return e == PolishEffort::kThorough ? "thorough" : "fast";
}

void UsePolish(PolishEffort effort, PlannerOptions* options) {
  options->polish = true;
  if (effort == PolishEffort::kThorough) {
    options->polish_options.best_restarts = 0;
    options->polish_options.screen_steps = 0;
    options->polish_options.hops = 3;
  } else {
    options->polish_options.best_restarts = 3;
    options->polish_options.screen_steps = 7;
    options->polish_options.hops = 1;
  }
}

const char* ConvergenceName(Convergence c) {
  return c == Convergence::kLiteral ? "literal" : "rounds";
}

const char* StepScopeName(StepScope s) { return s == StepScope::kEpisode ? "episode" : "restart"; }

const char* RestartStartName(RestartStart s) {
  return s == RestartStart::kContinue ? "continue" : "fresh";
}

namespace internal {

void ValidatePlanInput(int num_elements, const GraspModel& model, const PlannerOptions& options) {
  std::string error;
  if (!model.IsValid(&error)) throw InputError(error);
  if (!options.IsValid(&error)) throw InputError(error);
  if (num_elements < 1) throw InputError("the surface has no elements to grasp");
}

}  // namespace internal
}  // namespace trigrasp
