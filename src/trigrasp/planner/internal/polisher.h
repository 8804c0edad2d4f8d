#pragma once

// The polish (PolishGrasp, polish.h) as a class: its stages (polish.cpp: the ascent on blended
// normals, the hops, the check of the end), the ascent and its phases (polish_ascent.cpp: the
// model, the candidate steps and their order, the hop check, the trials, what failed crossings
// cost, the trust region) and the evaluations they share (polish_evaluation.cpp). docs/design.md,
// "The polish", says why each phase is there. Internal to the planner.

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/internal/corner_normals.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/mesh/trace.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/planner/internal/facet_planes.h"
#include "trigrasp/planner/internal/polish_step.h"
#include "trigrasp/planner/polish.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::internal {

// cos 30 degrees: an edge whose faces' normals are farther apart is sharp (as in the plan record's
// sharp_crossings).
constexpr double kCosSharp = 0.86602540378443865;

// PolishOptions::max_evaluations: an iteration evaluates at most this many trial steps (the
// confined, curved and free steps of TrySteps), and the check of the end (Verify) at most 2.
constexpr long kTrialsPerStep = 3;
constexpr long kCheckEvaluations = 2;

// Facets followed at once; the oldest is dropped beyond this.
constexpr std::size_t kMaxFollowedFacets = 32;

// A hop's first model must promise to pass the current Q within this share of the largest trust
// region, or the hop is given up (Polisher::Hop). The model is linear in the step and knows only
// the facets near the hop's start, so it promises most for the widest steps, which a hop's ascent
// seldom takes: over the whole region it would keep alive hops whose ascents end below the
// current Q, and those are most of what hops cost (docs/design.md, "The polish").
constexpr double kHopCheckRegion = 0.5;

// Facets asked of the evaluator beside the nearest one. Each costs the evaluator's search more,
// and the model needs only those that can become the nearest within a step (MaxOffsetChange);
// more than a few seldom can.
constexpr int kNearFacets = 8;

// What crossing the edges of its face cost a contact in free steps that failed (the ascent's edge
// bookkeeping, Polisher::RecordFailedCrossings).
struct CrossingCosts {
  int face = -1;             // the face they are of; in another face nothing is known
  bool stay = false;         // a crossing of a sharp edge failed: the contact stays in the face
  double shortfall[3] = {};  // per local edge: how far the last failed step across it fell short
  double move[3] = {};       // and that step's largest move

  // What a step from face `from` whose largest move is `largest` and whose trace is t may
  // expect to lose against its promise: the shortfall of the last failed step across the same
  // edge, scaled by the square of the moves' ratio.
  double ExpectedShortfall(int from, const TraceResult& t, double largest) const {
    if (from != face || t.crossings == 0 || t.first_edge < 0 || !(move[t.first_edge] > 0.0)) {
      return 0.0;
    }
    const double s = largest / move[t.first_edge];
    return shortfall[t.first_edge] * s * s;
  }
  // A step from face `from` across local edge `edge` (-1: none known) fell short of its promise
  // by short_by.
  void RecordFailure(int from, int edge, bool sharp, double short_by, double largest) {
    if (from != face) *this = CrossingCosts{from};
    stay = stay || sharp;
    if (edge < 0) return;
    shortfall[edge] = short_by;
    move[edge] = largest;
  }
};

// A grasp of the polish: its contacts, wrenches, normals and positions and, once evaluated
// (Polisher::Evaluate), its Q and the gradient of the facet nearest the origin, per contact in its
// face's plane, stacked as a 3n vector beside the stacked positions; in force closure also the
// hull's facets near the nearest one, by their points.
struct GraspState {
  std::vector<SurfacePoint> contacts;
  double q = 0.0;
  bool has_gradient = false;
  Eigen::VectorXd gradient;
  Eigen::VectorXd positions;
  Wrenches W;
  std::vector<Eigen::Vector3d> normals;
  std::vector<std::vector<int>> facet;              // the nearest facet's points
  std::vector<std::vector<std::vector<int>>> near;  // the facets near it, nearest first
};

// A facet of the hull at some grasp, followed as the wrenches move: the hyperplane through the
// same points (sums of the same wrench columns), its offset and its gradient at the current
// grasp.
struct FacetPlane {
  bool valid = false;
  double offset = 0.0;
  Eigen::VectorXd gradient;
};

// The facets an ascent follows, by their points, each with its plane at the current grasp once
// solved there: a step that fails leaves the grasp as it was, so the next model solves only the
// facets that step added. Beyond kMaxFollowedFacets the oldest is dropped.
struct FollowedFacets {
  std::vector<HullPoints> points;
  std::vector<FacetPlane> planes;  // at the current grasp, where solved
  std::vector<bool> solved;  // false for a facet added since, and for all once the grasp moved

  void Add(const HullPoints& p) {
    if (std::find(points.begin(), points.end(), p) != points.end()) return;
    points.push_back(p);
    planes.emplace_back();
    solved.push_back(false);
    if (points.size() > kMaxFollowedFacets) {
      points.erase(points.begin());
      planes.erase(planes.begin());
      solved.erase(solved.begin());
    }
  }
  // The grasp moved: every plane must be solved again.
  void UnsolveAll() { solved.assign(solved.size(), false); }
};

// The state of one ascent (Polisher::Ascend) from one iteration to the next.
struct AscentState {
  double size = 1.0;    // the mesh's largest radius, the trust region's unit
  double radius = 0.0;  // the trust region's
  // When the model at the start cannot promise to pass it within kHopCheckRegion of the largest
  // region, the ascent ends there (a hop that cannot pay); -infinity: no target.
  double target = 0.0;
  GraspState x;  // the current grasp, evaluated
  // The facets met so far (the nearest and its neighbours at each grasp kept), followed at the
  // current grasp; those within reach make the step's model.
  FollowedFacets facets;
  // What crossing an edge of its face cost each contact, as long as it is in that face
  // (docs/design.md, "The polish").
  std::vector<CrossingCosts> costs;
  // The curvature of Q along the ascent (UpdateCurvatureAfter), for the steps near its end.
  StepCurvature curvature;
};

// The steps an iteration may take from the current grasp (Polisher::SolveSteps).
struct CandidateSteps {
  PolishStep confined;  // every contact kept in its face
  StepFrame frame;      // confined's coordinates
  PolishStep curved;    // with curvature on confined's active set, near the optimum
  bool may_leave = false;
  // With may_leave: contacts free to go on into the faces beyond, each contact's trace, and the
  // step's promise less what its crossings cost before.
  PolishStep free;
  std::vector<TraceResult> traces;
  double worth = 0.0;
};

// What trying the ordered steps gave (Polisher::TrySteps).
struct Trial {
  const PolishStep* taken = nullptr;  // the first step that raised Q, or none
  GraspState y;                       // its grasp, evaluated
  int crossings = 0;                  // taken's edge crossings
  bool boundary = false;              // taken stopped a contact on a boundary edge
  double largest = 0.0;               // the largest move of the steps tried
};

class Polisher {
 public:
  Polisher(const TriangleMesh& mesh, const GraspModel& model, const PolishOptions& options);

  // The whole polish from `start` (validated): the ascents, the hops, the check of the end.
  PolishResult Run(const std::vector<SurfacePoint>& start);

  // The planner's time limit: past it, no step or hop begins (PolishTermination::kTimeLimit).
  void set_deadline(std::optional<std::chrono::steady_clock::time_point> deadline) {
    deadline_ = deadline;
  }

 private:
  // Stages (polish.cpp).
  PolishTermination BlendedThenAscend(const std::vector<SurfacePoint>& start, PolishResult* out);
  void Hop(PolishResult* out);
  PolishResult Finish(PolishTermination t, PolishResult* out) const;
  void Verify(PolishResult* out) const;

  // The ascent and its phases (polish_ascent.cpp).
  PolishTermination Ascend(const std::vector<SurfacePoint>& start, double target,
                           PolishResult* out);
  PolishModel BuildModel(AscentState* s) const;
  CandidateSteps SolveSteps(const AscentState& s, const PolishModel& model) const;
  std::vector<const PolishStep*> OrderSteps(const CandidateSteps& steps) const;
  bool PassesHopCheck(const AscentState& s, const PolishModel& model) const;
  Trial TrySteps(const std::vector<const PolishStep*>& order, const CandidateSteps& steps,
                 AscentState* s, PolishResult* out);
  void RecordFailedCrossings(const CandidateSteps& steps, double trial_q, AscentState* s) const;
  bool AdaptRadius(const Trial& trial, AscentState* s) const;
  void UpdateCurvatureAfter(const GraspState& x, const GraspState& y, const StepFrame& fr,
                            const PolishModel& model, const PolishStep& taken,
                            StepCurvature* curvature) const;

  // Evaluations (polish_evaluation.cpp).
  GraspState WrenchesAt(const std::vector<SurfacePoint>& contacts);
  GraspState Evaluate(GraspState e, PolishResult* out, double width = 0.0,
                      const std::function<double(double)>& radius_at = nullptr);
  Eigen::VectorXd TangentGradient(const GraspState& e, const Wrenches& dq_dw) const;
  FacetPlane FacetPlaneAt(const GraspState& e, const std::vector<std::vector<int>>& points) const;
  double MaxOffsetChange(const GraspState& x, double radius) const;
  // PolishOptions::max_evaluations: whether `evaluations` more leave the evaluations reserved
  // (the end's check, and during the ascent on blended normals the next ascent's start); when not,
  // limited_ is set.
  bool Affords(long evaluations);
  // Whether the deadline has passed (and then timed_out_ is set).
  bool Late();

  const TriangleMesh& mesh_;
  const GraspModel& model_;
  const PolishOptions& options_;
  CornerNormals corners_;  // PolishOptions::smooth_steps
  bool blended_ = false;   // WrenchesAt: the wrenches with blended normals
  int step_limit_ = 0;     // > 0: the ascent's steps, instead of max_iterations
  QualityOptions quality_;
  std::vector<double>* values_ = nullptr;  // record_values: where Evaluate appends each Q
  std::string refused_;                    // why the first unevaluable grasp was refused
  long spent_ = 0;                         // evaluations so far, of every stage
  long reserve_ = kCheckEvaluations;       // kept for what must follow (Affords)
  bool limited_ = false;                   // PolishOptions::max_evaluations stopped something
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  bool timed_out_ = false;  // the deadline stopped something
};

// Whether the step within the faces stops contact i on an edge of its face: only then can a step
// into the faces beyond promise more.
bool OnAnEdge(const SurfacePoint& contact, const PolishStep& confined, int i);
bool AllFinite(const std::vector<SurfacePoint>& contacts);
// p moved by d_alpha in its face, kept in the triangle (against rounding).
SurfacePoint InFace(const SurfacePoint& p, const Eigen::Vector2d& d_alpha);
// Adds x's nearest facet and the facets near it to those followed.
void Follow(const GraspState& x, FollowedFacets* facets);

}  // namespace trigrasp::internal
