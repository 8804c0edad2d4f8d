#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/polish.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp {

// How Algorithm 1 decides that a restart has converged (paper, lines 15-23).
enum class Convergence {
  // Rounds over a random permutation of the fingers until a whole round improves nothing (the
  // text: "this process repeats until no further improvements are possible"). Default.
  kRounds,
  // The pseudo-code as printed: Converged is set by the first finger of a round that fails to
  // improve Best, and the restart ends when that round is over.
  kLiteral,
};

// Where S and Best of Algorithm 1 live (lines 8-9).
enum class StepScope {
  // S = initial_step and Best = the start's Q at the start of every restart. Default.
  kRestart,
  // As printed: S and Best are set once, before the restart loop, and carried from each restart
  // to the next, so a later restart improves Best only when it beats every earlier one.
  kEpisode,
};

// How a restart after the first gets its start (line 12).
enum class RestartStart {
  kFresh,  // random grasps from the restart's own stream until one reaches Thr. Default.
  // As printed: "while Q(p) < Thr, p <- RandomGrasp" with p the previous restart's optimum,
  // which already reaches Thr, so the restart continues from it.
  kContinue,
};

inline constexpr double kMaxStep = 1.0;

// The paper's readings: where Algorithm 1 as printed and its text disagree, or say nothing, the
// planner's reading (each default) and the others (docs/design.md, "Algorithm 1 and its
// readings"). Planning needs none of them; they exist so that the fidelity study can compare
// the readings with the paper's numbers.
struct PaperReadings {
  Convergence convergence = Convergence::kRounds;
  StepScope step_scope = StepScope::kRestart;
  RestartStart restart_start = RestartStart::kFresh;
  // The order in which each round visits the fingers (line 15), 0-based: empty, a random
  // permutation per round (default); otherwise these fingers first, in this order, and the others
  // after them in a random permutation per round. All n fingers give a fixed order ({3, 0, 1, 2});
  // one finger ({3}) is the paper's "the exploration starts from [the fourth] finger" with the
  // rest as line 15's random permutation.
  std::vector<int> finger_order;
};

// Algorithm 1's options: the search (n, K, R, the step), how Q is computed, its safeguards, and
// its rules (a hand's reach); the paper's readings and the polish after the walks apart.
struct PlannerOptions {
  int fingers = 4;    // n
  int K = 100;        // random grasps that set the threshold Thr (Sec. V; Sec. IV says 90)
  int restarts = 10;  // R
  Metric metric = Metric::kL1;
  Evaluator evaluator = Evaluator::kFast;
  // S at the start of every restart (Sec. IV), in (0, kMaxStep]. A step moves a barycentric
  // coordinate by S, so from any point of a triangle a step of 1 leaves it; a larger one would
  // mean the same moves.
  double initial_step = 0.5;
  // S' = S (v - b) / |v| can grow when the best value crosses from negative to positive (v small,
  // b < 0); the step is capped here. The paper says only that S "decreases".
  double max_step = 0.5;
  // A restart ends when S falls below this, in [0, initial_step] (S -> 0 as v -> b, Sec. IV).
  // The paper does not say when it stops; 1e-2 gives about the paper's 3000 evaluations per episode
  // (Sec. V-A) on its objects, and smaller values change Q by about 1% for 2-5 times the
  // evaluations.
  double min_step = 1e-2;
  // A move counts as an improvement only when it raises Q by more than this. Without it a finger
  // whose moves leave the nearest facet unchanged can trade rounding-level gains forever. Being
  // far above the evaluator's rounding, it also lets pruning dismiss every move of a finger that
  // is not on the nearest facet with one support query.
  double min_improvement = 1e-9;
  // Exact pruning: a candidate proved unable to beat the current best is not fully evaluated.
  // It never changes the result or the path (a test checks).
  bool prune = true;
  // Safeguards against an endless loop; reaching one ends the plan with
  // PlanTermination::kSafeguardReached and a message.
  long max_draws_per_restart = 1000000;  // random grasps drawn to pass Thr
  int max_moves_per_improve = 100000;    // accepted moves of one finger in one Improve call
  // A bound on an episode's evaluations (the result's `evaluations`), 0 for none; otherwise at
  // least K + restarts. Deterministic: the K phase is evaluated whole, and what is left is shared
  // out equally among the restarts in their order (the first ones getting the remainder), each
  // restart's start search, walk and polish keeping within its share; a restart's walk checks it
  // before each grasp it evaluates and ends there with RestartTermination::kEvaluationLimit, its
  // best grasp so far kept. The same seed gives the same result on any number of threads. With
  // the polish, the restarts share half of what the K phase leaves beyond one evaluation per
  // restart, and the polish the rest with what the walks leave of theirs: polishing each walk as
  // it ends (PolishOptions::best_restarts 0), restart r's polish gets r's equal share of that half
  // and what r's walk left; polishing the best walks, each stage (the screens, then the polishes
  // that go on) shares what is left when it begins equally among its restarts in its order. A
  // polish keeps within its share (PolishOptions::max_evaluations: steps and hops while it
  // allows), is not run with fewer than kMinPolishEvaluations, and one the bound stopped ends
  // with PolishTermination::kEvaluationLimit.
  long max_evaluations = 0;
  // A bound on an episode's wall time in seconds, 0 for none, > 0 otherwise. Not deterministic:
  // where it stops depends on the machine's speed and load. Checked every 16 grasps the K phase
  // draws or evaluates, before each block of 16 draws of a start search and before each grasp a
  // walk evaluates. Past it, the K phase ends the plan with no grasp
  // (PlanTermination::kTimeLimit and a message saying so); a start search ends at its best draw so
  // far, and a walk at its best grasp so far, with RestartTermination::kTimeLimit; a restart not
  // started by then draws nothing (no grasp), and a polish takes no step or hop after it
  // (PolishTermination::kTimeLimit).
  double time_limit = 0.0;
  // 0: all cores. Threads take restarts, help the searches for a start still running once none
  // is left, and share the K phase; the result and every count are the same for any number.
  // With StepScope::kEpisode or RestartStart::kContinue a restart depends on the one before, so
  // the restarts run one after another (the K phase still shares the threads).
  int threads = 0;
  std::uint64_t seed = 1;
  bool record_curve = false;  // best-so-far Q after every evaluation, for Fig. 7
  // A hand's reach: every pair of contacts at most this far apart (mesh units), > 0; infinity,
  // the default, is no bound. Random grasps are drawn within it (grasp_rules.h: rejection, contact
  // by contact), the walk and the polish take no move beyond it, and a plan whose K draws found
  // no grasp within it ends with PlanTermination::kNoAdmissibleGrasp.
  double max_span = std::numeric_limits<double>::infinity();
  // A fingertip's size: a sphere of this radius (mesh units), > 0, touching the surface at each
  // contact on its outside cuts no other part of the mesh (internal/fingertip_rules.h: CGAL's
  // AABB distance from its centre); 0, the default, is a point fingertip, the paper's. Random
  // grasps are drawn with every contact reachable (rejection of whole draws), the walk and the
  // polish take no move to a point it cannot reach. Meshes only.
  double fingertip_radius = 0.0;
  // Where the paper is ambiguous: the planner's readings of it (their defaults) or the others.
  PaperReadings paper;
  // After each restart's walk, move all contacts together to a local optimum of Q on the mesh
  // (PolishGrasp, polish.h; its metric is this one's), scheduled over the restarts as
  // polish_options.best_restarts and screen_steps say. Off by default: the paper's algorithm is
  // the walk alone. Meshes only: a point cloud has no faces to move in.
  bool polish = false;
  PolishOptions polish_options;

  // False, and says why in *error (naming the field: "fingers must be at least 2, got 1"), when
  // an option is out of range.
  bool IsValid(std::string* error) const;
};

// The two settings of the polish that the command line and Python offer (`--polish`,
// `--polish-effort`). Every knob stays in PolishOptions for a caller who wants another one.
enum class PolishEffort {
  // The screened polish of the best 3 restarts with one hop: every restart's walk polished for
  // at most 7 steps, the 3 highest after that polished on to their ends, each ascent followed by
  // at most one hop. Of the settings measured (docs/performance.md), the highest Q within about
  // three times the walk's time.
  kFast,
  // Every restart's walk polished to its end, each ascent followed by up to 3 hops: a higher Q
  // (the best-known reference's setting) for two to three times the fast setting's time.
  kThorough,
};
const char* PolishEffortName(PolishEffort e);  // "fast", "thorough"

// Turns the polish on in *options with the setting of `effort` (polish_options.best_restarts,
// screen_steps and hops; the other polish options are left as they are).
void UsePolish(PolishEffort effort, PlannerOptions* options);

// How a restart ended (Algorithm 1, lines 15-23).
enum class RestartTermination {
  // No further improvement: a whole round improved nothing (Convergence::kRounds), or a finger
  // failed to improve Best (Convergence::kLiteral).
  kNoImprovement,
  // The step S fell below min_step (S -> 0 as the improvements shrink, Sec. IV).
  kStepBelowMinimum,
  // The restart's share of PlannerOptions::max_evaluations was spent (in the start search or the
  // walk): the walk ended at its best grasp so far.
  kEvaluationLimit,
  // PlannerOptions::time_limit passed: the start search ended at its best draw so far (no grasp
  // when it had none), or the walk at its best grasp so far.
  kTimeLimit,
};

// How a plan ended. The grasp's own quality (force closure or not) is in q, not here.
enum class PlanTermination {
  kCompleted,  // every restart searched its start and walked to one of its own endings
  // A safeguard of PlannerOptions stopped a search or a walk early (max_draws_per_restart,
  // max_moves_per_improve); `message` says which and in which restarts. The result is valid.
  kSafeguardReached,
  // No random grasp obeyed the rules (PlannerOptions::max_span, a jaw's opening and room): the
  // result has no contacts, q is -infinity and `message` says what was asked.
  kNoAdmissibleGrasp,
  // PlannerOptions::max_evaluations ended some restart early; the result is the best grasp found
  // within the bound, and `message` says which restarts it ended.
  kEvaluationLimit,
  // PlannerOptions::time_limit ended some restart early (or before it started); the result is
  // the best grasp found in time, or none (the limit passed in the K phase, or before any start
  // search had a draw), and `message` says which.
  kTimeLimit,
};

// How the random sampler ended.
enum class SampleTermination {
  kEvaluationsSpent,  // every one of the requested random grasps was evaluated
  // No draw obeyed the rules (PlannerOptions::max_span): no contacts, q is -infinity.
  kNoAdmissibleGrasp,
};

const char* RestartTerminationName(RestartTermination t);  // "no_improvement", ...
// "completed", "safeguard_reached", "no_admissible_grasp", "evaluation_limit", "time_limit"
const char* PlanTerminationName(PlanTermination t);
const char* SampleTerminationName(SampleTermination t);  // "evaluations_spent", ...
const char* ConvergenceName(Convergence c);              // "rounds", "literal"
const char* StepScopeName(StepScope s);                  // "restart", "episode"
const char* RestartStartName(RestartStart s);            // "fresh", "continue"

// One restart of Algorithm 1, its locations of type Location (grasp_surface.h).
template <typename Location>
struct BasicRestartResult {
  std::vector<Location> start;  // the random grasp that passed Thr
  double start_q = 0.0;
  std::vector<Location> contacts;  // the local optimum
  double q = 0.0;
  RestartTermination termination = RestartTermination::kNoImprovement;
  long draws = 0;                 // random grasps drawn to pass Thr
  bool threshold_reached = true;  // false: max_draws_per_restart hit, best draw used
  int move_limit_hits = 0;        // Algorithm 2 calls stopped by max_moves_per_improve
  long evaluations = 0;           // every Q the paper would compute in this restart
  long full_evaluations = 0;
  long pruned_evaluations = 0;
  int rounds = 0;
  // Per round, how many fingers improved Best (Algorithm 1, lines 18-22).
  std::vector<int> improved_fingers;
  double final_step = 0.0;             // S when the restart ended
  std::vector<double> accepted_q;      // Q after every accepted move (start first)
  std::vector<int> triangles_visited;  // distinct elements visited, per finger
  // Per finger, the sequence of locations it held (start first): every accepted move.
  std::vector<std::vector<Location>> paths;
  // record_curve: Q of each evaluation in order, NaN where pruned (proved below the best).
  std::vector<double> evaluated_q;
  double walk_q = 0.0;    // Q where the walk ended (q after a polish)
  bool polished = false;  // PlannerOptions::polish: `polish` says how it went
  PolishResult polish;    // its contacts are `contacts`, its evaluations are in `evaluations`
  // PolishOptions::screen_steps: whether the polish went on past the screen (`polish` then
  // counts both stages: steps, evaluations, crossings; its termination is the last stage's).
  bool polish_continued = false;
  // The most evaluations PlannerOptions::max_evaluations let this restart make (0: no bound): its
  // share; once polished, what it had made before its polish's last stage and that stage's
  // allotment. `evaluations` never exceeds it.
  long evaluation_budget = 0;

  // One line: "q 0.3796 from 0.2011, 3 rounds, 212 evaluations (31 full), no improvement".
  std::string BriefReport() const;
};

template <typename Location>
struct BasicPlanResult {
  std::vector<Location> contacts;  // the best of the restarts' optima
  double q = 0.0;
  bool force_closure = false;
  PlanTermination termination = PlanTermination::kCompleted;
  std::string message;     // empty when kCompleted; otherwise what the safeguards did
  double threshold = 0.0;  // Thr, the best of the K initial grasps
  int best_restart = -1;
  long evaluations = 0;                    // every Q the paper would compute (Fig. 7's x axis)
  long full_evaluations = 0;               // of which fully evaluated
  long pruned_evaluations = 0;             // of which proved unable to win without a hull
  std::vector<int> triangles_visited;      // per finger, in the best restart (Table IV)
  std::vector<int> triangles_visited_all;  // per finger, distinct over all restarts
  double seconds = 0.0;                    // wall time of planning
  std::vector<BasicRestartResult<Location>> restarts;
  // record_curve: best-so-far Q after each evaluation (K phase, then restarts in order).
  std::vector<double> curve;

  // One line: "q 0.3796 (force closure), 2253 evaluations (198 full), 10 restarts (7 no
  // improvement, 3 step below minimum), 27.1 ms", then the message of a safeguard.
  std::string BriefReport() const;
};

// The random sampler's result: the best of `evaluations` uniform random grasps (under
// PlannerOptions::max_span, the best of those of the draws that found a grasp within it).
template <typename Location>
struct BasicSampleResult {
  std::vector<Location> contacts;  // the best grasp drawn (the earliest on a tie)
  double q = 0.0;
  bool force_closure = false;
  SampleTermination termination = SampleTermination::kEvaluationsSpent;
  std::string message;
  long evaluations = 0;         // grasps drawn and evaluated
  long failed_draws = 0;        // draws that found no grasp within PlannerOptions::max_span
  long full_evaluations = 0;    // of which fully evaluated
  long pruned_evaluations = 0;  // of which proved below the best so far without a hull
  double seconds = 0.0;
  std::vector<double> curve;  // record_curve: best-so-far Q after each evaluation

  // One line: "q 0.3112 (force closure), best of 3000 random grasps (412 full), 12.0 ms".
  std::string BriefReport() const;
};

using RestartResult = BasicRestartResult<SurfacePoint>;
using PlanResult = BasicPlanResult<SurfacePoint>;
using SampleResult = BasicSampleResult<SurfacePoint>;
using CloudPlanResult = BasicPlanResult<CloudPoint>;
using CloudSampleResult = BasicSampleResult<CloudPoint>;

// Algorithm 1 on a surface. Deterministic: the same options give the same result for any
// number of threads (restart r draws from stream r + 1 of the seed; the K phase from stream 0).
// @throws InputError if model.IsValid() or options.IsValid() fails, or the surface is empty.
PlanResult PlanGrasp(const GraspSurface& surface, const GraspModel& model,
                     const PlannerOptions& options);
// The same on a point cloud.
CloudPlanResult PlanGrasp(const CloudGraspSurface& surface, const GraspModel& model,
                          const PlannerOptions& options);

// The paper's random-sampling baseline (Sec. V-A): draw `evaluations` random grasps, keep the
// best. Uses fingers, metric, evaluator, prune, seed and record_curve of the options; its first
// K grasps are the planner's K-phase grasps for the same seed.
// @throws InputError if model or options are invalid, evaluations < 1, or the surface is empty.
SampleResult SampleGrasps(const GraspSurface& surface, const GraspModel& model,
                          const PlannerOptions& options, long evaluations);
CloudSampleResult SampleGrasps(const CloudGraspSurface& surface, const GraspModel& model,
                               const PlannerOptions& options, long evaluations);

}  // namespace trigrasp
