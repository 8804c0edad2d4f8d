#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "smooth_ipopt/patch.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/planner/planner.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::smooth {

// A contact held on a patch: the patch's id and its parameters (u, v).
struct PatchContact {
  int patch = -1;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
};

// How an Ipopt solve ended, from its return status:
//   kConverged       Solve_Succeeded, Solved_To_Acceptable_Level
//   kStalled         Q stopped rising (SmoothOptions::stall_iterations; Ipopt's status is then
//                    User_Requested_Stop), Search_Direction_Becomes_Too_Small, Restoration_Failed
//                    (typical at the non-smooth optimum of Q, where several facets tie)
//   kIterationLimit  Maximum_Iterations_Exceeded, Maximum_CpuTime_Exceeded
//   kInfeasible      Infeasible_Problem_Detected
//   kFailure         anything else (invalid problem, invalid numbers, internal errors)
enum class SolveStatus { kConverged, kStalled, kIterationLimit, kInfeasible, kFailure };
const char* SolveStatusName(SolveStatus status);  // "converged", "stalled", ...

// How Ipopt gets Q's gradient over the patch parameters.
enum class SmoothGradient {
  // Danskin's gradient of Q with respect to the wrenches (QualityGradientOf: one evaluation of
  // Q), times the derivative of each contact's wrenches with respect to its (u, v), taken by
  // central differences of the patch's point and normal (geometry only, no Q evaluations).
  kAnalytic,
  // Central differences of Q itself: 4n evaluations per gradient (the first Table V's column).
  kFiniteDifference,
};
const char* SmoothGradientName(SmoothGradient g);  // "analytic", "fd"

struct SmoothOptions {
  Metric metric = Metric::kL1;
  SmoothGradient gradient = SmoothGradient::kAnalytic;
  Evaluator evaluator = Evaluator::kFast;
  int max_iterations = 100;  // Ipopt max_iter
  double tolerance = 1e-6;   // Ipopt tol (acceptable_tol is 100 times this)
  // The stop rule at Q's non-smooth optimum, where Ipopt's own test (tol, on the gradient) is
  // rarely met: a solve ends (SolveStatus::kStalled) once its best Q has risen by no more than
  // stall_tolerance over stall_iterations iterations, counted from when it last rose by more.
  // 0 iterations: no such rule, only Ipopt's tests and max_iterations.
  int stall_iterations = 15;
  double stall_tolerance = 1e-5;
  // Central-difference step of the gradient, relative to each parameter's Patch::scale.
  double fd_step = 1e-6;
  bool record_path = false;  // the contacts' positions at every Ipopt iterate
  // Runs Ipopt's first-order derivative checker at the start point (the report is returned).
  bool derivative_test = false;

  bool IsValid(std::string* error) const;
};

struct SmoothSolveResult {
  std::vector<PatchContact> start;
  double start_q = 0.0;
  std::vector<PatchContact> contacts;  // the best iterate Ipopt accepted (or its final point)
  double q = 0.0;
  bool force_closure = false;
  SolveStatus status = SolveStatus::kFailure;
  std::string ipopt_status;  // Ipopt's own status name, e.g. "Solve_Succeeded"
  int ipopt_code = 0;        // Ipopt::ApplicationReturnStatus
  int iterations = 0;
  long evaluations = 0;  // Q evaluations, including those of the finite differences
  // The optimum Ipopt reached is re-evaluated with the qhull reference (L1, fast evaluator):
  // an optimiser drives contacts into degenerate configurations (corners, symmetric grasps)
  // where the fast evaluator has been seen to overstate Q. When the two differ, q is qhull's
  // (or the start's, when that is higher) and this is the fast evaluator's value; NaN otherwise.
  double overstated_q = std::numeric_limits<double>::quiet_NaN();
  double seconds = 0.0;
  // record_path: per contact, its position at the start and after every Ipopt iterate (on the
  // patch: after Patch::Clamp), and Ipopt's raw parameters there (inside the box; a convex
  // polygon's constraints hold up to Ipopt's constraint tolerance).
  std::vector<std::vector<Eigen::Vector3d>> path;
  std::vector<std::vector<PatchContact>> path_uv;
  // derivative_test: Ipopt's derivative checker output, and whether it found no error.
  std::string derivative_report;
  bool derivative_ok = false;
};

// The contact at a patch point: P(uv) and N(uv) after clamping uv into the domain.
Contact PatchContactAt(const PatchSet& patches, const PatchContact& contact);

// Q of contacts held on patches (the project's evaluator, as the walker computes it).
double PatchGraspQuality(const PatchSet& patches, const std::vector<PatchContact>& contacts,
                         const GraspModel& model, const SmoothOptions& options);

// Maximises Q over the 2n patch parameters with Ipopt, each contact kept on its patch: the box
// bounds of its parameters, plus one linear constraint per edge of a convex polygon; a point is
// always evaluated after Patch::Clamp, so a contact never leaves its patch even where an interior
// point iterate violates a polygon constraint. Gradients of the exact Q (SmoothOptions::gradient;
// see the .cpp for why), the Hessian is Ipopt's limited-memory (L-BFGS) approximation; a solve
// ends by Ipopt's own tests, max_iterations or the stop rule (SmoothOptions::stall_iterations).
// Expected endings are statuses, never exceptions; throws InputError for invalid options, an
// unknown patch id or an empty start.
SmoothSolveResult OptimizeOnPatches(const PatchSet& patches, const std::vector<PatchContact>& start,
                                    const GraspModel& model, const SmoothOptions& options);

// One episode of the baseline, following the walker's protocol (Algorithm 1's K, R, fingers and
// seed): starts (a) are the walker's restart starts (PlanGrasp with the same options), each
// contact mapped to its face's patch by closest-point projection; with `assign` (one patch id per
// finger, starts (b)) restart r starts from uniform random parameters on those patches, drawn
// from stream 1000 + r of the seed. The result is the best of the R optimised grasps. The
// restarts run on planner.threads threads (0: all cores) and give the same results on any number.
struct SmoothEpisodeOptions {
  PlannerOptions planner;  // fingers, K, restarts, seed, metric, evaluator, threads
  SmoothOptions solver;
  std::vector<int> assign;  // empty, or one patch id per finger

  // planner's and solver's IsValid, and an assign of one id per finger; the reason names the
  // field ("assign has 3 patches for 4 fingers"). Whether the ids are patches is checked against
  // the patch set by RunSmoothEpisode.
  bool IsValid(std::string* error) const;
};

struct SmoothEpisodeResult {
  std::vector<SmoothSolveResult> restarts;
  int best_restart = -1;
  std::vector<PatchContact> contacts;
  std::vector<PatchContact> initial;  // the best restart's start
  double q = 0.0;
  bool force_closure = false;
  long evaluations = 0;  // over all restarts
  // The projections and the restarts' solves (not the walker's run), on the clock: the restarts
  // run on planner.threads threads.
  double seconds = 0.0;
  // Starts (a) only: the walker's episode from the same seed, for paired comparisons.
  bool has_walker = false;
  double walker_q = 0.0;
  double walker_seconds = 0.0;
  long walker_evaluations = 0;
  int walker_best_restart = -1;  // the walker's restart that gave its result (same start index)
  double max_projection_distance = 0.0;  // mesh start point to its patch point, over all starts
};

// `mesh` must carry patch ids (LoadMesh with the patch file's face_patch) for starts (a).
SmoothEpisodeResult RunSmoothEpisode(const TriangleMesh& mesh, const PatchSet& patches,
                                     const GraspModel& model, const SmoothEpisodeOptions& options);

}  // namespace trigrasp::smooth
