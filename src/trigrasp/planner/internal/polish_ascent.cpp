// The polish's ascent (Polisher::Ascend) and its phases, one function each: the model, the
// candidate steps and their order, the hop check, the trials, what failed crossings cost, the trust
// region and the curvature.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "trigrasp/internal/hull_facets.h"
#include "trigrasp/planner/internal/facet_planes.h"
#include "trigrasp/planner/internal/polisher.h"

namespace trigrasp::internal {

// The ascent from `start`, into *out (its contacts and Q only ever rise). target: when the model at
// the start cannot promise to pass it within kHopCheckRegion of the largest trust region, the
// ascent ends there (a hop that cannot pay).
PolishTermination Polisher::Ascend(const std::vector<SurfacePoint>& start, double target,
                                   PolishResult* result) {
  PolishResult& out = *result;
  AscentState s;
  s.size = mesh_.max_radius() > 0.0 ? mesh_.max_radius() : 1.0;
  s.radius = options_.initial_radius * s.size;
  s.target = target;
  // In force closure with the facets near the nearest one: how near depends on the nearest
  // one's gradient.
  s.x = Evaluate(WrenchesAt(start), &out, 0.0,
                 [&](double q) { return target > q ? options_.max_radius * s.size : s.radius; });
  out.contacts = start;
  out.start_q = out.q = s.x.q;
  if (!s.x.has_gradient) return PolishTermination::kNoGradient;
  Follow(s.x, &s.facets);
  s.costs.resize(start.size());
  const int limit = step_limit_ > 0 ? step_limit_ : options_.max_iterations;
  while (out.iterations < limit) {
    if (!Affords(kTrialsPerStep)) return PolishTermination::kEvaluationLimit;
    if (Late()) return PolishTermination::kTimeLimit;
    ++out.iterations;
    const PolishModel model = BuildModel(&s);
    const CandidateSteps steps = SolveSteps(s, model);
    const std::vector<const PolishStep*> order = OrderSteps(steps);
    // A smaller region cannot promise more (its steps are steps of this one).
    if (order.empty()) return PolishTermination::kConverged;
    if (out.iterations == 1 && target > s.x.q && !PassesHopCheck(s, model)) {
      return PolishTermination::kConverged;
    }
    Trial trial = TrySteps(order, steps, &s, &out);
    if (!AdaptRadius(trial, &s)) return PolishTermination::kConverged;
    if (trial.taken == nullptr) continue;
    ++out.accepted;
    out.crossings += trial.crossings;
    out.boundary_stops += trial.boundary ? 1 : 0;
    if (options_.bfgs_switch_threshold > 0.0) {
      UpdateCurvatureAfter(s.x, trial.y, steps.frame, model, *trial.taken, &s.curvature);
    }
    s.x = std::move(trial.y);
    out.contacts = s.x.contacts;
    out.q = s.x.q;
    if (!s.x.has_gradient) return PolishTermination::kNoGradient;
    s.facets.UnsolveAll();
    Follow(s.x, &s.facets);
  }
  return PolishTermination::kIterationLimit;
}

// The model: Q near x is the least offset of the facets near the nearest one, each linearised
// (outside force closure, the distance along its separating direction). The followed facets'
// planes are solved at x where they are not yet; a facet whose plane no longer supports the hull
// is dropped, and those that can become the nearest within a step (MaxOffsetChange) join the
// model, nearest first, up to bundle_size functions.
PolishModel Polisher::BuildModel(AscentState* s) const {
  const GraspState& x = s->x;
  PolishModel model;
  model.gradients.push_back(x.gradient);
  model.offsets.push_back(0.0);
  // The curvature needs the facets' points.
  const bool curved = options_.bfgs_switch_threshold > 0.0;
  if (curved) model.points.push_back(x.facet);
  const double reach = MaxOffsetChange(x, s->radius);
  if (!(x.q > 0.0)) return model;
  struct Near {
    double offset;
    std::size_t index;  // in the facets, once replaced by kept
  };
  std::vector<Near> near;
  FollowedFacets& facets = s->facets;
  FollowedFacets kept;
  for (std::size_t j = 0; j < facets.points.size(); ++j) {
    FacetPlane f =
        facets.solved[j] ? std::move(facets.planes[j]) : FacetPlaneAt(x, facets.points[j]);
    if (!f.valid) continue;
    const bool nearest = facets.points[j] == x.facet;
    kept.points.push_back(std::move(facets.points[j]));
    kept.solved.push_back(true);
    if (f.offset <= x.q + reach && !nearest) near.push_back({f.offset, kept.points.size() - 1});
    kept.planes.push_back(std::move(f));
  }
  facets = std::move(kept);
  std::stable_sort(near.begin(), near.end(),
                   [](const Near& a, const Near& b) { return a.offset < b.offset; });
  for (const Near& f : near) {
    if (static_cast<int>(model.gradients.size()) >= options_.bundle_size) break;
    model.gradients.push_back(facets.planes[f.index].gradient);
    model.offsets.push_back(std::max(0.0, f.offset - x.q));
    if (curved) model.points.push_back(facets.points[f.index]);
  }
  return model;
}

// The model's steps: with every contact kept in its face (exact in the wrenches, which are affine
// in a contact's position on a face), and with the contacts free to go on into the faces beyond
// (the trace unfolds the step across each edge met; the model knows nothing of the faces beyond,
// so that step is solved only when the faces' edges are what holds the first one back, and it is
// worth what the edges it crosses have cost before). Near the optimum (the linear step promises
// less than bfgs_switch_threshold of Q) also the step with curvature on the linear step's active
// set.
CandidateSteps Polisher::SolveSteps(const AscentState& s, const PolishModel& model) const {
  const GraspState& x = s.x;
  const int n = static_cast<int>(x.contacts.size());
  CandidateSteps steps;
  std::vector<bool> kept_in(n, true);
  steps.confined =
      SolveLinearStep(mesh_, x.contacts, x.normals, model, s.radius, kept_in, &steps.frame);
  if (s.curvature.valid && x.q > 0.0 && steps.confined.predicted > 0.0 &&
      steps.confined.predicted < options_.bfgs_switch_threshold * x.q) {
    steps.curved = SolveCurvedStep(steps.frame, steps.confined, s.curvature.B, s.radius);
  }
  for (int i = 0; i < n; ++i) {
    // Across a sharp edge a failed crossing keeps the contact in its face.
    kept_in[i] = s.costs[i].stay && s.costs[i].face == x.contacts[i].face;
    steps.may_leave =
        steps.may_leave || (!kept_in[i] && OnAnEdge(x.contacts[i], steps.confined, i));
  }
  steps.traces.resize(n);
  if (!steps.may_leave) return steps;
  steps.free = SolveLinearStep(mesh_, x.contacts, x.normals, model, s.radius, kept_in);
  double cost = 0.0;
  for (int i = 0; i < n; ++i) {
    if (kept_in[i]) {
      steps.traces[i].end = InFace(x.contacts[i], steps.free.alpha.segment<2>(2 * i));
      continue;
    }
    const Eigen::Vector3d di = steps.free.d.segment<3>(3 * i);
    steps.traces[i] = TraceOnMesh(mesh_, x.contacts[i], di, di.norm());
    cost = std::max(cost, s.costs[i].ExpectedShortfall(x.contacts[i].face, steps.traces[i],
                                                       steps.free.largest));
  }
  steps.worth = steps.free.predicted - cost;
  return steps;
}

// The order in which the steps are tried: the step with curvature first; the free step before
// the confined one when it promises more; when the free step is the only step left, it must be
// worth trying (a step that keeps failing at an edge ends the ascent). A step that promises less
// than min_gain is not tried.
std::vector<const PolishStep*> Polisher::OrderSteps(const CandidateSteps& steps) const {
  std::vector<const PolishStep*> order;
  if (steps.curved.predicted >= options_.min_gain) order.push_back(&steps.curved);
  if (steps.may_leave && steps.free.predicted > steps.confined.predicted * (1.0 + 1e-3) + 1e-15 &&
      (steps.worth >= options_.min_gain || steps.confined.predicted >= options_.min_gain)) {
    order.push_back(&steps.free);
  }
  if (steps.confined.predicted >= options_.min_gain) order.push_back(&steps.confined);
  return order;
}

// The hop check, at a hop's first model: whether a step within kHopCheckRegion of the largest
// trust region, every contact free to leave its face, promises to pass the target.
bool Polisher::PassesHopCheck(const AscentState& s, const PolishModel& model) const {
  const GraspState& x = s.x;
  const PolishStep widest = SolveLinearStep(mesh_, x.contacts, x.normals, model,
                                            kHopCheckRegion * options_.max_radius * s.size,
                                            std::vector<bool>(x.contacts.size(), false));
  return x.q + widest.predicted > s.target;
}

// Each step in order, with the exact Q, until one raises it. A step to contacts the rules refuse,
// or whose coordinates overflowed, fails untried. A step across edges is first held against an
// upper bound on Q there, the least support value in the normals of the followed facets' planes
// through the moved wrenches (PlanesBound): crossing turns a contact's normal, and the bound often
// shows the jump for a fraction of an evaluation. A step evaluated and failed still tells which
// facets held it back: they join those followed.
Trial Polisher::TrySteps(const std::vector<const PolishStep*>& order, const CandidateSteps& steps,
                         AscentState* s, PolishResult* out) {
  const GraspState& x = s->x;
  const int n = static_cast<int>(x.contacts.size());
  Trial trial;
  for (const PolishStep* step : order) {
    std::vector<SurfacePoint> contacts(n);
    trial.crossings = 0;
    trial.boundary = false;
    trial.largest = std::max(trial.largest, step->largest);
    const bool free = step == &steps.free;
    for (int i = 0; i < n; ++i) {
      if (!free) {
        contacts[i] = InFace(x.contacts[i], step->alpha.segment<2>(2 * i));
        continue;
      }
      contacts[i] = steps.traces[i].end;
      trial.crossings += steps.traces[i].crossings;
      trial.boundary = trial.boundary || steps.traces[i].stopped_at_boundary;
    }
    if (options_.admissible && !options_.admissible(contacts)) continue;  // a step that failed
    // At coordinates beyond about 1e77 the step's geometry overflows (products of squared
    // lengths) and its coordinates can come out non-finite: a step that failed too.
    if (!AllFinite(contacts)) continue;
    GraspState at = WrenchesAt(contacts);
    double trial_q = free && x.q > 0.0 ? PlanesBound(at.W, s->facets.points, quality_.metric,
                                                     model_.wrenches_per_contact())
                                       : std::numeric_limits<double>::infinity();
    if (trial_q > x.q) {
      // The facets near y are found with its Q, for the next step's model.
      trial.y = Evaluate(std::move(at), out, MaxOffsetChange(x, 2.0 * s->radius));
      if (!(trial.y.q > x.q) && trial.y.has_gradient) Follow(trial.y, &s->facets);
      if (trial.y.q > x.q) {
        trial.taken = step;
        break;
      }
      trial_q = std::isnan(trial.y.q) ? x.q : trial.y.q;  // unevaluable: it gained nothing
    }
    if (free) RecordFailedCrossings(steps, trial_q, s);
  }
  return trial;
}

// The edge bookkeeping after a free step failed with Q (or its bound) trial_q. Q jumps across an
// edge, as the contact's normal does, and the model, made in the faces the contacts are in, does
// not see the jump: each edge the step crossed keeps the step's shortfall against its promise and
// its largest move. A later free step across the edge is worth its promise less the shortfall
// times the square of its largest move over that one (a model's error shrinks so with the step; a
// jump does not, and keeps such a step worth less than nothing). Across a sharp edge (> 30
// degrees) a failed crossing keeps the contact in its face.
void Polisher::RecordFailedCrossings(const CandidateSteps& steps, double trial_q,
                                     AscentState* s) const {
  const GraspState& x = s->x;
  for (std::size_t i = 0; i < x.contacts.size(); ++i) {
    const TraceResult& trace = steps.traces[i];
    if (trace.crossings == 0) continue;
    const bool sharp =
        mesh_.face_normals().row(trace.end.face).dot(mesh_.face_normals().row(x.contacts[i].face)) <
        kCosSharp;
    s->costs[i].RecordFailure(x.contacts[i].face, trace.first_edge, sharp,
                              steps.free.predicted - (trial_q - x.q), steps.free.largest);
  }
}

// The trust region after the trials: after a step taken it doubles when the step reached it and
// gained at least 3/4 of what the model promised, and halves when the step gained less than 1/4;
// when no step raised Q it becomes half the smaller of itself and the largest move tried. False
// when it has shrunk to 1e-12 of the mesh (the ascent has converged).
bool Polisher::AdaptRadius(const Trial& trial, AscentState* s) const {
  if (trial.taken == nullptr) {
    s->radius = 0.5 * std::min(s->radius, trial.largest);
    return s->radius > 1e-12 * s->size;
  }
  const double ratio = (trial.y.q - s->x.q) / trial.taken->predicted;
  if (ratio >= 0.75 && trial.taken->on_boundary) {
    s->radius = std::min(2.0 * s->radius, options_.max_radius * s->size);
  } else if (ratio < 0.25) {
    s->radius *= 0.5;
  }
  return true;
}

// After the step `taken` from x to y: the damped BFGS update of the curvature (UpdateCurvature),
// from the change of the Lagrangian's gradient, sum_f lambda_f G(f), with each function's facet
// solved again at y (FacetPlaneAt). Made afresh when a contact changed face (the coordinates are
// the faces'); left as it was when a facet no longer supports the hull at y.
void Polisher::UpdateCurvatureAfter(const GraspState& x, const GraspState& y, const StepFrame& fr,
                                    const PolishModel& model, const PolishStep& taken,
                                    StepCurvature* curvature) const {
  const int n = static_cast<int>(x.contacts.size());
  const int k = static_cast<int>(fr.G.cols());
  bool same = x.q > 0.0 && y.q > 0.0 && taken.lambda.size() == k &&
              static_cast<int>(model.points.size()) == k;
  for (int i = 0; same && i < n; ++i) same = x.contacts[i].face == y.contacts[i].face;
  if (!same) {
    curvature->valid = false;
    return;
  }
  const int m = static_cast<int>(fr.G.rows());
  Eigen::VectorXd change = Eigen::VectorXd::Zero(m);  // minus the gradient's change
  for (int f = 0; f < k; ++f) {
    if (!(taken.lambda(f) > 1e-12)) continue;
    const FacetPlane at = FacetPlaneAt(y, model.points[f]);
    if (!at.valid) return;
    change += taken.lambda(f) * (fr.G.col(f) - fr.T.transpose() * at.gradient);
  }
  const Eigen::VectorXd step = fr.T.transpose() * (y.positions - x.positions);
  UpdateCurvature(step, change, curvature);
}

bool OnAnEdge(const SurfacePoint& contact, const PolishStep& confined, int i) {
  const SurfacePoint q = InFace(contact, confined.alpha.segment<2>(2 * i));
  return std::min({q.alpha1, q.alpha2, 1.0 - q.alpha1 - q.alpha2}) <= 1e-9;
}

bool AllFinite(const std::vector<SurfacePoint>& contacts) {
  return std::all_of(contacts.begin(), contacts.end(), [](const SurfacePoint& p) {
    return std::isfinite(p.alpha1) && std::isfinite(p.alpha2);
  });
}

SurfacePoint InFace(const SurfacePoint& p, const Eigen::Vector2d& d_alpha) {
  SurfacePoint q = p;
  q.alpha1 = std::max(0.0, p.alpha1 + d_alpha(0));
  q.alpha2 = std::max(0.0, p.alpha2 + d_alpha(1));
  const double sum = q.alpha1 + q.alpha2;
  if (sum > 1.0) {
    q.alpha1 /= sum;
    q.alpha2 /= sum;
  }
  return q;
}

void Follow(const GraspState& x, FollowedFacets* facets) {
  if (x.q <= 0.0) return;
  facets->Add(x.facet);
  for (const auto& points : x.near) facets->Add(points);
}

}  // namespace trigrasp::internal
