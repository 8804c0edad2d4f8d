// How planning results end, and the one-line reports they print.
#include <cstdio>
#include <string>

#include "trigrasp/planner/planner.h"

namespace trigrasp {
namespace {

std::string Format(const char* format, double a, long b, long c) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

std::string Milliseconds(double seconds) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f ms", 1000.0 * seconds);
  return buf;
}

const char* ClosureText(bool force_closure) {
  return force_closure ? "force closure" : "no force closure";
}

// "no improvement" from "no_improvement".
std::string Spaced(const char* name) {
  std::string s = name;
  for (char& c : s) c = c == '_' ? ' ' : c;
  return s;
}

}  // namespace

const char* RestartTerminationName(RestartTermination t) {
  switch (t) {
    case RestartTermination::kNoImprovement:
      return "no_improvement";
    case RestartTermination::kStepBelowMinimum:
      return "step_below_minimum";
    case RestartTermination::kEvaluationLimit:
      return "evaluation_limit";
    case RestartTermination::kTimeLimit:
      return "time_limit";
  }
  return "?";
}

const char* PlanTerminationName(PlanTermination t) {
  switch (t) {
    case PlanTermination::kCompleted:
      return "completed";
    case PlanTermination::kSafeguardReached:
      return "safeguard_reached";
    case PlanTermination::kNoAdmissibleGrasp:
      return "no_admissible_grasp";
    case PlanTermination::kEvaluationLimit:
      return "evaluation_limit";
    case PlanTermination::kTimeLimit:
      return "time_limit";
  }
  return "?";
}

const char* SampleTerminationName(SampleTermination t) {
  switch (t) {
    case SampleTermination::kEvaluationsSpent:
      return "evaluations_spent";
    case SampleTermination::kNoAdmissibleGrasp:
      return "no_admissible_grasp";
  }
  return "?";
}

template <typename Location>
std::string BasicRestartResult<Location>::BriefReport() const {
  char buf[200];
  std::snprintf(buf, sizeof buf, "q %.6g from %.6g, %d rounds, %ld evaluations (%ld full), %s", q,
                start_q, rounds, evaluations, full_evaluations,
                Spaced(RestartTerminationName(termination)).c_str());
  std::string report = buf;
  if (!threshold_reached) report += ", no draw reached Thr";
  if (move_limit_hits > 0) report += ", move limit reached";
  return report;
}

template <typename Location>
std::string BasicPlanResult<Location>::BriefReport() const {
  std::string report = Format("q %.6g (", q, 0, 0) + ClosureText(force_closure) + "), " +
                       std::to_string(evaluations) + " evaluations (" +
                       std::to_string(full_evaluations) + " full), " +
                       std::to_string(restarts.size()) + " restarts";
  int no_improvement = 0, step = 0, bounded = 0;
  for (const auto& r : restarts) {
    (r.termination == RestartTermination::kNoImprovement      ? no_improvement
     : r.termination == RestartTermination::kStepBelowMinimum ? step
                                                              : bounded) += 1;
  }
  if (!restarts.empty()) {
    report += " (" + std::to_string(no_improvement) + " no improvement, " + std::to_string(step) +
              " step below minimum" +
              (bounded > 0 ? ", " + std::to_string(bounded) + " ended by a bound" : "") + ")";
  }
  report += ", " + Milliseconds(seconds);
  if (termination != PlanTermination::kCompleted) report += "; " + message;
  return report;
}

template <typename Location>
std::string BasicSampleResult<Location>::BriefReport() const {
  std::string report = Format("q %.6g (", q, 0, 0) + ClosureText(force_closure) + "), best of " +
                       std::to_string(evaluations) + " random grasps (" +
                       std::to_string(full_evaluations) + " full), " + Milliseconds(seconds);
  if (!message.empty()) report += "; " + message;
  return report;
}

template struct BasicRestartResult<SurfacePoint>;
template struct BasicRestartResult<CloudPoint>;
template struct BasicPlanResult<SurfacePoint>;
template struct BasicPlanResult<CloudPoint>;
template struct BasicSampleResult<SurfacePoint>;
template struct BasicSampleResult<CloudPoint>;

}  // namespace trigrasp
