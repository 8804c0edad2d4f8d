// Algorithm 1: K random grasps set the threshold Thr, then R restarts each search a start that
// reaches Thr and walk it to a local optimum; the plan is the best of the R optima.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <type_traits>

#include "trigrasp/check.h"
#include "trigrasp/error.h"
#include "trigrasp/planner/internal/draw_search.h"
#include "trigrasp/planner/internal/grasp_evaluator.h"
#include "trigrasp/planner/internal/grasp_rules.h"
#include "trigrasp/planner/internal/plan_with_rules.h"
#include "trigrasp/planner/internal/polish_schedule.h"
#include "trigrasp/planner/internal/restart.h"
#include "trigrasp/planner/internal/validate.h"
#include "trigrasp/planner/planner.h"
#include "trigrasp/planner/worker_pool.h"

namespace trigrasp {
namespace {

using internal::Tally;
constexpr double kInf = std::numeric_limits<double>::infinity();
// The K phase is evaluated in blocks of this many grasps. Fixed, so that no count depends on the
// number of threads.
constexpr int kThresholdBlock = 50;

// A restart whose start search drew no grasp under the rules: no contacts, q -infinity.
template <typename Location>
void NoStart(BasicRestartResult<Location>* out) {
  out->q = out->start_q = out->walk_q = -kInf;
  out->threshold_reached = false;
}

// A restart that the time limit stopped before its start search: no draws, no grasp.
template <typename Location>
void NotBegun(int fingers, BasicRestartResult<Location>* out) {
  NoStart(out);
  out->termination = RestartTermination::kTimeLimit;
  out->paths.assign(fingers, {});
  out->triangles_visited.assign(fingers, 0);
}

// After restart r's start search ended (*out holds its counts): the walk from its start, or no
// grasp when it has none (and then, when the time limit ended the search, that termination).
template <typename Location>
void WalkFromSearch(const BasicGraspSurface<Location>& surface, const GraspModel& model,
                    const PlannerOptions& options, const internal::GraspRules<Location>& rules,
                    internal::DrawSearch<Location>* search, const internal::RestartBounds& bounds,
                    BasicRestartResult<Location>* out, internal::StepState* carried = nullptr) {
  if (search->start().empty()) {
    if (search->timed_out()) {
      NotBegun(options.fingers, out);
    } else {
      NoStart(out);
    }
    return;
  }
  // A search the time limit ended gives the walk its best draw; the walk, past the limit too,
  // ends there with RestartTermination::kTimeLimit.
  internal::Restart<Location>(surface, model, options, rules, search->start(), search->rng(), out,
                              bounds)
      .Walk(carried);
}

// The K phase (Algorithm 1, lines 3-7): the best Q of K random grasps, drawn from stream 0, the
// same stream as the random sampler, so both start from the same grasps. The grasps are evaluated
// in blocks of kThresholdBlock, each with the best Q of its own block so far as the cutoff, so the
// blocks can run on any threads and the counts do not depend on how many there are. Thr is that
// of evaluating the K grasps one by one. A draw that found no grasp under the rules is not
// evaluated; when none found one, Thr stays -infinity.
// PlannerOptions::time_limit is checked before every kThresholdCheck-th grasp of a block; past
// it, the phase evaluates no more (the restarts then do not begin).
struct ThresholdPhase {
  double thr = -kInf;
  int admissible = 0;  // draws that found a grasp under the rules
  Tally tally;
  std::vector<double> evaluated_q;  // record_curve
  bool timed_out = false;           // the time limit passed during the phase
};
constexpr int kThresholdCheck = 16;

template <typename Location>
ThresholdPhase Threshold(const BasicGraspSurface<Location>& surface, const GraspModel& model,
                         const PlannerOptions& options, const internal::GraspRules<Location>& rules,
                         const internal::RestartBounds& bounds, int threads) {
  Rng rng = StreamRng(options.seed, 0);
  std::vector<std::vector<Location>> grasps(options.K);
  ThresholdPhase phase;
  for (int k = 0; k < options.K; ++k) {
    if (k % kThresholdCheck == 0 && bounds.Past()) {
      phase.timed_out = true;
      return phase;
    }
    phase.admissible += rules.Draw(surface, options.fingers, rng, &grasps[k]) ? 1 : 0;
  }

  struct Block {
    Tally tally;
    double best = -kInf;
    std::vector<double> q;
  };
  // Draws the rules must still admit are evaluated in full: the threshold is the best of those
  // they admit, which need not be the best Q.
  const bool exact = !rules.draws_admitted();
  std::vector<double> q_of(exact ? options.K : 0, -kInf);
  const int blocks = (options.K + kThresholdBlock - 1) / kThresholdBlock;
  std::vector<Block> results(blocks);
  std::atomic<bool> timed_out{false};
  ParallelFor(blocks, threads, [&](int b) {
    internal::GraspEvaluator<Location> evaluator(surface, model, options);
    Block& block = results[b];
    const int end = std::min(options.K, (b + 1) * kThresholdBlock);
    for (int k = b * kThresholdBlock; k < end; ++k) {
      if ((k - b * kThresholdBlock) % kThresholdCheck == 0 && (timed_out.load() || bounds.Past())) {
        timed_out.store(true);
        return;
      }
      if (grasps[k].empty()) continue;
      const double q = evaluator.EvaluateGrasp(grasps[k], exact ? -kInf : block.best, &block.tally);
      if (exact) q_of[k] = q;
      if (options.record_curve) block.q.push_back(q);
      if (!std::isnan(q)) block.best = std::max(block.best, q);
    }
  });

  phase.timed_out = timed_out.load();
  for (const Block& block : results) {
    phase.tally.Add(block.tally);
    phase.evaluated_q.insert(phase.evaluated_q.end(), block.q.begin(), block.q.end());
    phase.thr = std::max(phase.thr, block.best);
  }
  if (exact) {
    // The best admitted draw, in the order of Q (the earliest on a tie).
    std::vector<int> order(options.K);
    for (int k = 0; k < options.K; ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return q_of[a] > q_of[b]; });
    phase.thr = -kInf;
    phase.admissible = 0;
    for (const int k : order) {
      if (!grasps[k].empty() && rules.AdmitsGrasp(grasps[k])) {
        phase.thr = q_of[k];
        phase.admissible = 1;
        break;
      }
    }
  }
  return phase;
}

// The R restarts (Algorithm 1, lines 11-23) on `threads` threads. A thread takes the next restart
// not yet started and searches its start; when every restart has been started it helps the search
// that has drawn the most so far (the one likely to need the most more, the draws being
// heavy-tailed). The thread whose block ends a search goes on with that restart's walk.
template <typename Location>
std::vector<BasicRestartResult<Location>> RunRestarts(
    double thr, const BasicGraspSurface<Location>& surface, const GraspModel& model,
    const std::vector<PlannerOptions>& restart_options,
    const std::vector<internal::RestartBounds>& bounds, const internal::GraspRules<Location>& rules,
    int threads) {
  using DrawSearch = internal::DrawSearch<Location>;
  const PlannerOptions& options = restart_options[0];
  const int R = options.restarts;
  std::vector<std::unique_ptr<DrawSearch>> searches(R);
  for (int r = 0; r < R; ++r) {
    searches[r] = std::make_unique<DrawSearch>(r, thr, surface, restart_options[r], rules);
  }
  std::vector<BasicRestartResult<Location>> results(R);
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  RunOnThreads(threads, [&] {
    try {
      internal::GraspEvaluator<Location> draws(
          surface, model, options);  // never holds a grasp: no remembered normals
      typename DrawSearch::Block block;
      while (!failed.load()) {
        int r = next++;
        if (r < R && bounds[r].Past()) {  // the time limit passed before this restart began
          NotBegun(options.fingers, &results[r]);
          continue;
        }
        if (r < R) {
          searches[r]->Start();
        } else {
          r = -1;
          for (int k = 0; k < R; ++k) {
            if (searches[k]->open() &&
                (r < 0 || searches[k]->generated() > searches[r]->generated()))
              r = k;
          }
          if (r < 0) return;
        }
        DrawSearch& search = *searches[r];
        // The time limit is checked before each block of draws (kDrawBlock of them).
        while (!failed.load()) {
          const bool ended = bounds[r].Past() && search.Expire();
          if (!ended) {
            if (!search.Claim(&block)) break;
            search.Evaluate(&draws, &block);
            if (!search.Finish(block)) continue;
          }
          results[r] = std::move(*search.result());
          WalkFromSearch(surface, model, options, rules, &search, bounds[r], &results[r]);
          break;
        }
      }
    } catch (...) {
      failed.store(true);
      throw;
    }
  });
  return results;
}

// The restarts one after another, for the readings of Algorithm 1 in which a restart depends on
// the one before (StepScope::kEpisode: S and Best carried; RestartStart::kContinue: the previous
// optimum as the start). Each start search is the same as on threads: draws from stream r + 1
// in blocks, up to the first that reaches Thr.
template <typename Location>
std::vector<BasicRestartResult<Location>> RunRestartsInOrder(
    double thr, const BasicGraspSurface<Location>& surface, const GraspModel& model,
    const std::vector<PlannerOptions>& restart_options,
    const std::vector<internal::RestartBounds>& bounds,
    const internal::GraspRules<Location>& rules) {
  using DrawSearch = internal::DrawSearch<Location>;
  const PlannerOptions& options = restart_options[0];
  const int R = options.restarts;
  std::vector<BasicRestartResult<Location>> results(R);
  internal::GraspEvaluator<Location> draws(surface, model, options);
  internal::StepState episode;
  internal::StepState* carried =
      options.paper.step_scope == StepScope::kEpisode ? &episode : nullptr;
  for (int r = 0; r < R; ++r) {
    if (bounds[r].Past()) {  // the time limit passed before this restart began
      NotBegun(options.fingers, &results[r]);
      continue;
    }
    if (r > 0 && options.paper.restart_start == RestartStart::kContinue &&
        !results[r - 1].contacts.empty()) {
      // The previous optimum reaches Thr (every walk ends at or above its start), so line 12's
      // loop draws nothing; the walk draws from the restart's own stream.
      Rng rng = StreamRng(options.seed, static_cast<std::uint64_t>(r) + 1);
      internal::Restart<Location>(surface, model, options, rules, results[r - 1].contacts, rng,
                                  &results[r], bounds[r])
          .Walk(carried);
      continue;
    }
    DrawSearch search(r, thr, surface, restart_options[r], rules);
    search.Start();
    typename DrawSearch::Block block;
    bool found = false;
    while (!found) {
      if (bounds[r].Past() && search.Expire()) {
        found = true;
        break;
      }
      if (!search.Claim(&block)) break;
      search.Evaluate(&draws, &block);
      found = search.Finish(block);
    }
    TRIGRASP_CHECK(found, "a start search ended without a start");
    results[r] = std::move(*search.result());
    WalkFromSearch(surface, model, options, rules, &search, bounds[r], &results[r], carried);
  }
  return results;
}

int ThreadCount(int requested, int work) {
  int t = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, std::min(t, work));
}

void AppendCurve(const std::vector<double>& evaluated_q, double* best, std::vector<double>* curve) {
  for (const double q : evaluated_q) {
    if (!std::isnan(q)) *best = std::max(*best, q);
    curve->push_back(*best);
  }
}

// What the safeguards did, for PlanResult::message; empty when none was reached.
template <typename Location>
std::string SafeguardMessage(const BasicPlanResult<Location>& result,
                             const PlannerOptions& options) {
  std::string draws, moves;
  for (std::size_t r = 0; r < result.restarts.size(); ++r) {
    const RestartTermination t = result.restarts[r].termination;
    if (t == RestartTermination::kEvaluationLimit || t == RestartTermination::kTimeLimit) continue;
    if (!result.restarts[r].threshold_reached) draws += " restart " + std::to_string(r);
    if (result.restarts[r].move_limit_hits > 0) moves += " restart " + std::to_string(r);
  }
  std::string message;
  if (!draws.empty()) {
    message = "no random grasp reached Thr within " +
              std::to_string(options.max_draws_per_restart) + " draws in" + draws +
              "; the best draw was used";
  }
  if (!moves.empty()) {
    if (!message.empty()) message += "; ";
    message += "a finger reached max_moves_per_improve (" +
               std::to_string(options.max_moves_per_improve) + " moves) in" + moves;
  }
  return message;
}

// "the time limit (0.5 s)".
std::string TimeLimitText(const PlannerOptions& options) {
  char limit[64];
  std::snprintf(limit, sizeof limit, "%g", options.time_limit);
  return std::string("the time limit (") + limit + " s)";
}

// What the bounds did, for PlanResult::message, and the termination they give (kCompleted when
// neither ended a restart): the time limit's before the evaluations'.
template <typename Location>
PlanTermination BoundMessage(const BasicPlanResult<Location>& result, const PlannerOptions& options,
                             std::string* message) {
  std::string evaluations, time;
  for (std::size_t r = 0; r < result.restarts.size(); ++r) {
    const BasicRestartResult<Location>& rr = result.restarts[r];
    const bool polish_cut =
        rr.polished && rr.polish.termination == PolishTermination::kEvaluationLimit;
    if (rr.termination == RestartTermination::kEvaluationLimit || polish_cut) {
      evaluations += " " + std::to_string(r);
    }
    if (rr.termination == RestartTermination::kTimeLimit ||
        (rr.polished && rr.polish.termination == PolishTermination::kTimeLimit)) {
      time += " " + std::to_string(r);
    }
  }
  std::string said;
  if (!time.empty()) said = TimeLimitText(options) + " ended restarts" + time;
  if (!evaluations.empty()) {
    said += std::string(said.empty() ? "" : "; ") + "the evaluation bound (" +
            std::to_string(options.max_evaluations) + " evaluations) ended restarts" + evaluations;
  }
  if (said.empty()) return PlanTermination::kCompleted;
  *message = said + "; the best grasp found within the bound was kept";
  return time.empty() ? PlanTermination::kEvaluationLimit : PlanTermination::kTimeLimit;
}

}  // namespace

namespace internal {

template <typename Location>
BasicPlanResult<Location> PlanWithRules(const BasicGraspSurface<Location>& surface,
                                        const GraspModel& model, const PlannerOptions& options,
                                        const GraspRules<Location>& rules) {
  internal::ValidatePlanInput(surface.num_elements(), model, options);
  if (options.polish && surface.triangle_mesh() == nullptr) {
    throw InputError("polish moves the contacts over a triangle mesh, and this surface has none");
  }
  const auto t0 = std::chrono::steady_clock::now();

  const int threads = ThreadCount(options.threads, options.restarts);
  std::optional<std::chrono::steady_clock::time_point> deadline;
  if (options.time_limit > 0.0) {
    deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double>(options.time_limit));
  }
  internal::RestartBounds k_bounds;
  k_bounds.deadline = deadline;
  const ThresholdPhase k_phase = Threshold(surface, model, options, rules, k_bounds, threads);
  BasicPlanResult<Location> result;
  result.threshold = k_phase.thr;
  auto no_grasp = [&](const std::string& message) {
    result.contacts.clear();
    result.q = -kInf;
    result.force_closure = false;
    result.best_restart = -1;
    result.termination = PlanTermination::kNoAdmissibleGrasp;
    result.message = message;
    result.triangles_visited.assign(options.fingers, 0);
    result.triangles_visited_all.assign(options.fingers, 0);
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
  };
  if (k_phase.timed_out) {
    result.evaluations = k_phase.tally.evaluations;
    result.full_evaluations = k_phase.tally.full;
    result.pruned_evaluations = k_phase.tally.pruned;
    no_grasp(TimeLimitText(options) + " passed in the K phase, after " +
             std::to_string(k_phase.tally.evaluations) + " of its " + std::to_string(options.K) +
             " random grasps evaluated; no restart began, so there is no grasp");
    result.termination = PlanTermination::kTimeLimit;
    return result;
  }
  if (k_phase.admissible == 0) {
    result.evaluations = result.full_evaluations = result.pruned_evaluations = 0;
    return no_grasp("none of the K = " + std::to_string(options.K) +
                    " random draws found a grasp with " + rules.Describe());
  }
  // The bounds: what the K phase left of max_evaluations, shared out in restart order (the first
  // ones the remainder); a restart's start search draws no more grasps than its share.
  const int R = options.restarts;
  std::vector<PlannerOptions> restart_options(R, options);
  std::vector<internal::RestartBounds> bounds(R);
  for (int r = 0; r < R; ++r) bounds[r].deadline = deadline;
  if (options.max_evaluations > 0) {
    const long left = options.max_evaluations - k_phase.tally.evaluations;
    TRIGRASP_CHECK(left >= R, "max_evaluations below K + restarts passed validation");
    // With the polish, half of what is left beyond one evaluation per restart is the polish's:
    // the walks share the rest, and the polish gets its half and what the walks leave of theirs.
    const long polish = options.polish ? (left - R) / 2 : 0;
    const long walks = left - polish;
    const bool polish_each = options.polish && options.polish_options.best_restarts == 0;
    for (int r = 0; r < R; ++r) {
      bounds[r].evaluations = walks / R + (r < walks % R ? 1 : 0);
      if (polish_each) bounds[r].polish = polish / R + (r < polish % R ? 1 : 0);
      restart_options[r].max_draws_per_restart =
          std::min(options.max_draws_per_restart, bounds[r].evaluations);
    }
  }
  const bool in_order = options.paper.step_scope == StepScope::kEpisode ||
                        options.paper.restart_start == RestartStart::kContinue;
  result.restarts =
      in_order ? RunRestartsInOrder(k_phase.thr, surface, model, restart_options, bounds, rules)
               : RunRestarts(k_phase.thr, surface, model, restart_options, bounds, rules, threads);
  for (int r = 0; r < R; ++r) {
    BasicRestartResult<Location>& rr = result.restarts[r];
    rr.evaluation_budget = std::max(rr.evaluation_budget, bounds[r].evaluations);
    // A start search that drew its share without reaching Thr was ended by the bound, not by
    // the safeguard.
    if (bounds[r].evaluations > 0 && !rr.threshold_reached &&
        rr.draws >= restart_options[r].max_draws_per_restart &&
        restart_options[r].max_draws_per_restart < options.max_draws_per_restart) {
      rr.termination = RestartTermination::kEvaluationLimit;
    }
  }
  if (options.polish && options.polish_options.best_restarts > 0) {
    if constexpr (std::is_same_v<Location, SurfacePoint>) {
      internal::RestartBounds polish_bounds;
      polish_bounds.deadline = deadline;
      // What the K phase and the walks left of the bound is the polish's.
      long left = -1;
      if (options.max_evaluations > 0) {
        left = options.max_evaluations - k_phase.tally.evaluations;
        for (const auto& rr : result.restarts) left -= rr.evaluations;
      }
      internal::PolishBestWalks(surface, model, options, rules, polish_bounds, left, threads,
                                &result.restarts);
    } else {
      TRIGRASP_CHECK(false, "polish on a point cloud passed validation");
    }
  }

  const int n = options.fingers;
  std::vector<std::set<int>> visited_all(n);
  result.evaluations = k_phase.tally.evaluations;
  result.full_evaluations = k_phase.tally.full;
  result.pruned_evaluations = k_phase.tally.pruned;
  for (int r = 0; r < options.restarts; ++r) {
    const BasicRestartResult<Location>& rr = result.restarts[r];
    if (result.best_restart < 0 || rr.q > result.q) {
      result.best_restart = r;
      result.q = rr.q;
    }
    result.evaluations += rr.evaluations;
    result.full_evaluations += rr.full_evaluations;
    result.pruned_evaluations += rr.pruned_evaluations;
    // A restart whose start search its bound ended before a grasp has no paths.
    TRIGRASP_CHECK(rr.paths.empty() || static_cast<int>(rr.paths.size()) == n,
                   "a restart's paths are not one per finger");
    for (int i = 0; i < static_cast<int>(rr.paths.size()); ++i) {
      for (const Location& p : rr.paths[i]) visited_all[i].insert(ElementOf(p));
    }
  }
  TRIGRASP_CHECK(result.best_restart >= 0, "a plan without a best restart");
  if (result.restarts[result.best_restart].contacts.empty()) {
    std::string bound_message;
    const PlanTermination bound = BoundMessage(result, options, &bound_message);
    if (bound == PlanTermination::kTimeLimit) {  // no restart had a grasp in time
      no_grasp(TimeLimitText(options) +
               " passed before any restart's start search found a grasp; there is no grasp");
      result.termination = bound;
      return result;
    }
    // Every restart's search came out empty (the K phase found some, the draws after it none).
    return no_grasp("no restart drew a grasp with " + rules.Describe() + " in " +
                    std::to_string(options.max_draws_per_restart) + " draws");
  }
  const BasicRestartResult<Location>& best = result.restarts[result.best_restart];
  result.contacts = best.contacts;
  result.force_closure = result.q > 0.0;
  result.triangles_visited = best.triangles_visited;
  result.triangles_visited_all.resize(n);
  for (int i = 0; i < n; ++i) {
    result.triangles_visited_all[i] = static_cast<int>(visited_all[i].size());
  }
  result.message = SafeguardMessage(result, options);
  result.termination =
      result.message.empty() ? PlanTermination::kCompleted : PlanTermination::kSafeguardReached;
  std::string bound_message;
  const PlanTermination bound = BoundMessage(result, options, &bound_message);
  if (bound != PlanTermination::kCompleted) {
    result.termination = bound;
    result.message = result.message.empty() ? bound_message : bound_message + "; " + result.message;
  }
  if (options.record_curve) {
    double running = -kInf;
    AppendCurve(k_phase.evaluated_q, &running, &result.curve);
    for (const auto& rr : result.restarts) AppendCurve(rr.evaluated_q, &running, &result.curve);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

template PlanResult PlanWithRules(const GraspSurface&, const GraspModel&, const PlannerOptions&,
                                  const GraspRules<SurfacePoint>&);
template CloudPlanResult PlanWithRules(const CloudGraspSurface&, const GraspModel&,
                                       const PlannerOptions&, const GraspRules<CloudPoint>&);

}  // namespace internal

namespace {

// The rules PlannerOptions sets (WithOptionRules).
template <typename Location>
BasicPlanResult<Location> Plan(const BasicGraspSurface<Location>& surface, const GraspModel& model,
                               const PlannerOptions& options) {
  return internal::WithOptionRules(surface, options, [&](const internal::GraspRules<Location>& r) {
    return internal::PlanWithRules(surface, model, options, r);
  });
}

}  // namespace

PlanResult PlanGrasp(const GraspSurface& surface, const GraspModel& model,
                     const PlannerOptions& options) {
  return Plan(surface, model, options);
}

CloudPlanResult PlanGrasp(const CloudGraspSurface& surface, const GraspModel& model,
                          const PlannerOptions& options) {
  return Plan(surface, model, options);
}

}  // namespace trigrasp
