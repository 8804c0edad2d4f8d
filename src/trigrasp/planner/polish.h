#pragma once

// Joint refinement of a grasp on the mesh: every contact moves at once, towards a local optimum
// of Q, each within its face or straight on across the edges it meets (TraceOnMesh).

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp {

struct PolishOptions {
  Metric metric = Metric::kL1;
  // The trust region: how far a step may move each contact along each of two orthonormal
  // directions of its face's plane, in units of the mesh's largest radius. It doubles after a
  // step that reached it and gained at least 3/4 of what the model promised, halves after one
  // that gained less than 1/4, and after a step that did not raise Q it becomes half that step.
  double initial_radius = 0.02;
  double max_radius = 0.2;
  // The polish stops when no step within the trust region can promise a gain in Q of at least
  // this (the model's linear program says so), or the region has shrunk to 1e-12 of the mesh.
  double min_gain = 1e-9;
  // Near the optimum, where the linear step promises less than this fraction of Q, a step with
  // curvature goes first: on the linear step's active set, with a quasi-Newton estimate of Q's
  // curvature along the ascent (PolishGrasp). 0: linear steps only. Finite, >= 0.
  double bfgs_switch_threshold = 1e-3;
  // A safeguard on each ascent (the first, and each hop's); the first's reaching it is said in
  // the termination.
  int max_iterations = 2000;
  // After the ascent: at most this many hops, each a contact on an edge put in the face across
  // and the ascent gone on from there, kept when it ends higher (0: none).
  int hops = 0;
  // Before the ascent on the faces' normals: at most this many steps of an ascent with each
  // contact's normal blended across its face from normals at its corners (per corner, the
  // area-weighted mean normal of the faces around the vertex within 30 degrees of the face's own,
  // so sharp edges stay sharp: trigrasp/internal/corner_normals.h). Q is then continuous across the
  // mesh's smooth edges, at which the faces' normals jump and the ascent on them stops; the ascent
  // on the faces' normals goes on from where this one ended, and the polish ends at the better of
  // that and the start. 0: none.
  int smooth_steps = 0;
  // A bound on the polish's evaluations (PolishResult::evaluations), 0 for none; otherwise at least
  // kMinPolishEvaluations. The polish takes a step, a hop or the ascent on blended normals only
  // while what is left of the bound covers it and the check of its end (a step at most 3
  // evaluations, a hop's or an ascent's start 1, the end's check 2), and ends at its best grasp so
  // far with PolishTermination::kEvaluationLimit when the bound stopped it. Deterministic.
  long max_evaluations = 0;
  // At most this many facets (the nearest, then those within the trust region's reach, nearest
  // first) make the model; a local optimum of n contacts has up to 2n + 1 active facets.
  int bundle_size = 64;
  bool record_values = false;  // PolishResult::evaluated_q: Q of every evaluation, in order
  // What a grasp must obey besides lying on the mesh (a hand's reach, a jaw's room; the planner
  // sets it from its rules): a step to contacts it refuses is not evaluated and counts as a step
  // that failed. Empty: every grasp is admitted. The start must be admitted.
  std::function<bool(const std::vector<SurfacePoint>&)> admissible;

  // How the planner schedules the polish over its restarts (PlanGrasp with
  // PlannerOptions::polish; PolishGrasp, which polishes one grasp, ignores both, and
  // PlannerOptions::IsValid checks them). best_restarts 0 polishes every restart's walk as it
  // ends; N > 0 only the N restarts whose walks ended highest (ties: the earlier restart), once
  // every walk has ended. The plan is the best restart either way; the others keep their walks'
  // ends (RestartResult::polished false).
  int best_restarts = 0;
  // With best_restarts N > 0: 0 ranks the restarts by their walks' Q; S > 0 first polishes every
  // restart's walk for at most S steps (a screen: the ascent alone, no hops), ranks the restarts by
  // the Q so reached, and the N highest go on polishing from there (hops included); the others keep
  // their screens' ends. The Q a few steps of the ascent reach tells which walks lead to the
  // highest optima better than the walks' own Q does (docs/design.md, "The polish").
  int screen_steps = 0;

  // False, and says why in *error (naming the field), when an option of the ascent is out of
  // range.
  bool IsValid(std::string* error) const;
};

// The least PolishOptions::max_evaluations other than 0: the start, one step and the end's check.
inline constexpr long kMinPolishEvaluations = 6;

enum class PolishTermination {
  kConverged,       // no step of at least min_gain in Q exists within the trust region (as the
                    // model, and a failed crossing's shortfall, promise)
  kIterationLimit,  // max_iterations steps were tried
  kNoGradient,      // Q has no facet to follow (a lower-dimensional hull), or Q of the start
                    // cannot be evaluated (PolishResult::unevaluable): the grasp stays
  // PolishOptions::max_evaluations left too few evaluations for the next step or hop: the grasp
  // is the best so far (valid, possibly not yet a local optimum).
  kEvaluationLimit,
  // The planner's PlannerOptions::time_limit passed before the next step or hop (PolishGrasp
  // itself has no clock): the grasp is the best so far.
  kTimeLimit,
};
const char* PolishTerminationName(PolishTermination t);  // "converged", ...

struct PolishResult {
  std::vector<SurfacePoint> contacts;  // never worse than the start: Q only rises
  double start_q = 0.0;
  double q = 0.0;
  PolishTermination termination = PolishTermination::kConverged;
  std::string message;        // what the termination means, in words
  int iterations = 0;         // steps tried
  int accepted = 0;           // of which raised Q
  long evaluations = 0;       // Q evaluations, the start's included
  int crossings = 0;          // edges the contacts crossed in accepted steps (a hop: one)
  int boundary_stops = 0;     // accepted steps in which a contact stopped on a boundary edge
  int hops = 0;               // hops kept (PolishOptions::hops)
  int smooth_iterations = 0;  // of iterations, those of the ascent on blended normals
  // Evaluations the library could not answer (PolishGrasp): a trial so refused is a step that
  // failed, the end's check so refused is skipped (polish.cpp, Verify), and a start so refused
  // leaves q and start_q NaN and the termination kNoGradient.
  int unevaluable = 0;
  // record_values: Q of each evaluation, the start's first (NaN where unevaluable).
  std::vector<double> evaluated_q;
  // NaN, or the fast evaluator's Q of the end when the qhull reference disagreed with it (q is
  // then the reference's; see polish.cpp, Verify).
  double overstated_q = std::numeric_limits<double>::quiet_NaN();

  // One line: "q 0.4123 from 0.3951, 37 steps (21 accepted), 38 evaluations, 4 edge crossings,
  // 0 hops, converged" (with "2 unevaluable, " before the termination when there were some).
  std::string BriefReport() const;
};

// Refines `start` (n contacts on `mesh`) to a local optimum of Q under `model` and
// options.metric, by sequential linear programming in a trust region: Q near the grasp is the
// least offset of the hull's facets near the nearest one (the evaluator finds them with Q, and
// the facets met before are followed as the wrenches move), each linearised in the contacts'
// positions (Danskin's derivative, quality_gradient.h); the step maximises the least of them
// within the region, a linear program (GLPK). Near the optimum
// (PolishOptions::bfgs_switch_threshold) a step with curvature goes first: the facets and the face
// rows that the linear step leaves active are held, and a quasi-Newton model of the Lagrangian's
// curvature (damped BFGS, from the facets' gradients solved again after each step) makes the step
// on them a linear system, which ends the linear steps' zigzag along a ridge of few facets. Two
// linear steps are considered: one that keeps every contact in its face, where the wrenches are
// affine in the positions, and, when that one stops a contact on an edge, one that lets contacts go
// on across (a contact whose step across a sharp edge failed stays in that face; a failed
// crossing's shortfall is kept, and when only a step across that edge is left, it is tried only if
// its promise still exceeds that shortfall scaled to its size). Each step is tried with the exact Q
// and kept only when it raises Q; a step across edges is first held against an upper bound on Q
// there, the least support value in the normals of the followed facets' planes through the moved
// wrenches, and is not evaluated when that bound already shows it fails (crossing turns a contact's
// normal, and Q often falls). Then, with options.hops, up to that many hops: a contact the ascent
// left on an edge is put in the face across (where its normal, and so Q, jumps) and the ascent goes
// on from there, kept when it ends higher. Deterministic (no random choices). A grasp whose Q the
// library cannot evaluate (the fast evaluator falls back to the qhull reference at a degeneracy it
// cannot resolve, and under kLinf the reference refuses Minkowski sums beyond
// QualityOptions::max_linf_points: 4 contacts of 8 edges are 8^4 points; the polish drives grasps
// into the ties where that happens) is a step that failed, counted in unevaluable. Throws
// InputError when the model, the options or a start point is invalid.
PolishResult PolishGrasp(const TriangleMesh& mesh, const GraspModel& model,
                         const std::vector<SurfacePoint>& start, const PolishOptions& options = {});

}  // namespace trigrasp
