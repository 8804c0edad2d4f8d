// Joint refinement: a trust-region ascent of Q over all contacts, on the mesh.
#include "trigrasp/planner/polish.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "trigrasp/error.h"
#include "trigrasp/mesh/internal/corner_normals.h"
#include "trigrasp/mesh/trace.h"
#include "trigrasp/planner/internal/facet_planes.h"
#include "trigrasp/planner/internal/polish_counts.h"
#include "trigrasp/planner/internal/polish_step.h"
#include "trigrasp/quality/internal/fast_evaluation.h"
#include "trigrasp/quality/internal/support.h"
#include "trigrasp/quality/internal/validate_input.h"
#include "trigrasp/quality/quality_gradient.h"

namespace trigrasp {

namespace {

// cos 30 degrees: an edge whose faces' normals are farther apart is sharp (as in the plan record's
// sharp_crossings).
constexpr double kCosSharp = 0.86602540378443865;

// What crossing the edges of its face cost a contact in free steps that failed
// (Polisher::Ascend).
struct EdgeCosts {
  int face = -1;             // the face they are of; in another face nothing is known
  bool stay = false;         // a crossing of a sharp edge failed: the contact stays in the face
  double shortfall[3] = {};  // per local edge: how far the last failed step across it fell short
  double move[3] = {};       // and that step's largest move
  // What a step from face `from` whose largest move is `largest` and whose trace is t may
  // expect to lose against its promise.
  double Of(int from, const TraceResult& t, double largest) const {
    if (from != face || t.crossings == 0 || t.first_edge < 0 || !(move[t.first_edge] > 0.0)) {
      return 0.0;
    }
    const double s = largest / move[t.first_edge];
    return shortfall[t.first_edge] * s * s;
  }
  void Failed(int from, int edge, bool sharp, double short_by, double largest) {
    if (from != face) *this = EdgeCosts{from};
    stay = stay || sharp;
    if (edge < 0) return;
    shortfall[edge] = short_by;
    move[edge] = largest;
  }
};

// One evaluated grasp: its Q and the gradient of the facet nearest the origin, per contact in
// its face's plane, stacked as a 3n vector beside the stacked positions; in force closure also
// the hull's facets near the nearest one, by their points.
struct Evaluated {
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
struct Facet {
  bool valid = false;
  double offset = 0.0;
  Eigen::VectorXd gradient;
};

// Facets followed at once; the oldest is dropped beyond this.
constexpr std::size_t kMaxFacets = 32;
// The facets an ascent follows (Polisher::Ascend), by their points, each with its plane at the
// current grasp once solved there: a step that fails leaves the grasp as it was, so the next model
// solves only the facets that step added. Beyond kMaxFacets the oldest is dropped.
struct Followed {
  std::vector<internal::HullPoints> points;
  std::vector<Facet> at;     // at the current grasp, where solved
  std::vector<bool> solved;  // false for a facet added since, and for all once the grasp moved

  void Add(const internal::HullPoints& p) {
    if (std::find(points.begin(), points.end(), p) != points.end()) return;
    points.push_back(p);
    at.emplace_back();
    solved.push_back(false);
    if (points.size() > kMaxFacets) {
      points.erase(points.begin());
      at.erase(at.begin());
      solved.erase(solved.begin());
    }
  }
  void Moved() { solved.assign(solved.size(), false); }
};
// A hop's first model must promise to pass the current Q within this share of the largest trust
// region, or the hop is given up (Polisher::Hop). The model is linear in the step and knows only
// the facets near the hop's start, so it promises most for the widest steps, which a hop's ascent
// seldom takes; a promise over the whole region keeps alive hops whose ascents end below the
// current Q and spends most of the hops' evaluations on them, while half the region gives up
// those hops at a negligible loss of Q.
constexpr double kHopCheckRegion = 0.5;
// Facets asked of the evaluator beside the nearest one. Each costs the search more; more than
// this makes the polish slower on the paper's meshes without raising its Q.
constexpr int kNearFacets = 8;

class Polisher {
 public:
  Polisher(const TriangleMesh& mesh, const GraspModel& model, const PolishOptions& options)
      : mesh_(mesh), model_(model), options_(options), corners_(mesh, kCosSharp) {
    quality_.metric = options.metric;
    quality_.group_size = model.wrenches_per_contact();
  }

  // The grasp at `contacts`, not yet evaluated: its wrenches, normals and positions (normals:
  // the faces'; the wrenches' are blended across the faces in the ascent on blended normals).
  Evaluated At(const std::vector<SurfacePoint>& contacts) {
    const int n = static_cast<int>(contacts.size());
    const int m = model_.wrenches_per_contact();
    Evaluated e;
    e.contacts = contacts;
    e.W.resize(6, n * m);
    e.normals.resize(n);
    e.positions.resize(3 * n);
    Wrenches block;
    for (int i = 0; i < n; ++i) {
      Contact c = ContactAt(mesh_, contacts[i]);
      e.normals[i] = c.n_out;
      if (blended_) c.n_out = corners_.At(contacts[i]);
      internal::ContactWrenchesOfValidModel(c, model_, &block);
      e.W.middleCols(i * m, m) = block;
      e.positions.segment<3>(3 * i) = c.p;
    }
    return e;
  }

  // Q of grasp e (At); width > 0: the facets up to width beyond the nearest are found too; with
  // reach, those within Reach(e, reach(Q)) of it, which the evaluation's own gradient decides.
  // Counted in out. A grasp whose Q the library cannot evaluate (every path of the fast evaluator
  // met a degeneracy and its fallback refused it: under kLinf the reference enumerates the
  // Minkowski sum, and 4 contacts of 8 edges are 8^4 points, more than max_linf_points) has Q NaN
  // and no gradient, and counts as unevaluable.
  Evaluated Evaluate(Evaluated e, PolishResult* out, double width = 0.0,
                     const std::function<double(double)>& reach = nullptr) {
    const Wrenches& W = e.W;
    // As EvaluateQuality, with the facets near the nearest one asked for.
    const internal::UnitScaled unit(W);
    internal::NearFacets near;
    near.max_count = kNearFacets;
    // The search for facets near the nearest is bounded by their count (kNearFacets): every
    // facet's offset is below the largest wrench's norm.
    if (reach) width = 2.0 * W.colwise().norm().maxCoeff();
    near.width = std::ldexp(width, -unit.exponent());
    ++out->evaluations;
    QualityResult r;
    try {
      r = unit.Restore(internal::FastQualityWithFacet(unit.wrenches(), unit.Scale(quality_),
                                                      nullptr, width > 0.0 ? &near : nullptr));
    } catch (const InputError& refused) {
      ++out->unevaluable;
      if (refused_.empty()) refused_ = refused.what();
      e.q = std::numeric_limits<double>::quiet_NaN();
      if (values_ != nullptr) values_->push_back(e.q);
      return e;
    }
    // The ascent on blended normals evaluates another Q than the mesh's: NaN in the record.
    if (values_ != nullptr) {
      values_->push_back(blended_ ? std::numeric_limits<double>::quiet_NaN() : r.q);
    }
    e.q = r.q;
    QualityGradient g = QualityGradientOf(W, r, quality_);
    if (!g.valid) return e;
    e.gradient = TangentGradient(e, g.dq_dw);
    e.facet = std::move(g.facet_points);
    e.has_gradient = true;
    const double limit =
        reach ? r.q + Reach(e, reach(r.q)) : std::numeric_limits<double>::infinity();
    for (std::size_t f = 1; f < near.normals.size(); ++f) {
      if (std::ldexp(near.offsets[f], unit.exponent()) > limit) break;  // nearest first
      std::vector<std::vector<int>> points = SupportingPoints(W, near.normals[f], quality_);
      if (!points.empty()) e.near.push_back(std::move(points));
    }
    return e;
  }

  // dQ/dp of every contact in its face's plane, stacked.
  Eigen::VectorXd TangentGradient(const Evaluated& e, const Wrenches& dq_dw) const {
    const int n = static_cast<int>(e.normals.size());
    const std::vector<Eigen::Vector3d> dp =
        ContactPositionGradient(e.W, dq_dw, model_.wrenches_per_contact(), model_.torque_scale);
    Eigen::VectorXd out(3 * n);
    for (int i = 0; i < n; ++i) {
      out.segment<3>(3 * i) = dp[i] - dp[i].dot(e.normals[i]) * e.normals[i];
    }
    return out;
  }

  // The facet through `points` at grasp e: the point of their affine hull nearest the origin
  // gives the offset b and normal u, and db = sum_j lambda_j u . dP_j. Valid when the hyperplane
  // still supports the hull (no wrench, or Minkowski point, beyond it).
  Facet FacetAt(const Evaluated& e, const std::vector<std::vector<int>>& points) const {
    Facet f;
    const internal::AffineFoot foot = internal::NearestOnAffineHull(e.W, points);
    const Eigen::VectorXd& lambda = foot.weights;
    const int k = static_cast<int>(points.size());
    f.offset = foot.point.norm();
    if (!(f.offset > 0.0)) return f;
    const Wrench u = foot.point / f.offset;
    const double scale = e.W.colwise().norm().maxCoeff();
    const double support =
        internal::SupportValue(e.W, u, quality_.metric, model_.wrenches_per_contact());
    if (support > f.offset + 1e-9 * scale) return f;  // no longer a facet
    Wrenches dq_dw = Wrenches::Zero(6, e.W.cols());
    for (int j = 0; j < k; ++j) {
      for (const int c : points[j]) dq_dw.col(c) += lambda(j) * u;
    }
    f.gradient = TangentGradient(e, dq_dw);
    f.valid = true;
    return f;
  }

  // How far beyond the nearest facet a facet may be and still become the nearest within a step
  // of the trust region: the most a step can change the nearest facet's offset, twice over.
  double Reach(const Evaluated& x, double radius) const {
    double reach = 0.0;
    const int n = static_cast<int>(x.contacts.size());
    for (int i = 0; i < n; ++i) reach += x.gradient.segment<3>(3 * i).norm();
    return 2.0 * std::sqrt(2.0) * radius * reach;
  }

  PolishResult Run(const std::vector<SurfacePoint>& start) {
    PolishResult out;
    values_ = options_.record_values ? &out.evaluated_q : nullptr;
    const PolishTermination t = options_.smooth_steps > 0
                                    ? BlendedThenAscend(start, &out)
                                    : Ascend(start, -std::numeric_limits<double>::infinity(), &out);
    if (t != PolishTermination::kNoGradient) Hop(&out);
    return Finish(t, &out);
  }

  // PolishOptions::smooth_steps: the start's Q, the ascent on blended normals from it (at most
  // smooth_steps steps), then the ascent on the faces' normals from where that one ended; the
  // grasp that ascent reaches replaces the start when its Q is higher. Every evaluation and step
  // is counted; the termination is the second ascent's.
  PolishTermination BlendedThenAscend(const std::vector<SurfacePoint>& start, PolishResult* out) {
    const Evaluated x = Evaluate(At(start), out);
    out->contacts = start;
    out->start_q = out->q = x.q;
    if (std::isnan(x.q)) return PolishTermination::kNoGradient;
    PolishResult blended;
    blended_ = true;
    step_limit_ = options_.smooth_steps;
    Ascend(start, -std::numeric_limits<double>::infinity(), &blended);
    blended_ = false;
    step_limit_ = 0;
    PolishResult faces;
    const PolishTermination t =
        Ascend(blended.contacts, -std::numeric_limits<double>::infinity(), &faces);
    internal::AddPolishWork(blended, out);
    internal::AddPolishWork(faces, out);
    out->smooth_iterations += blended.iterations;
    if (faces.q > out->q) {
      out->contacts = faces.contacts;
      out->q = faces.q;
      internal::AddPolishMoves(blended, out);
      internal::AddPolishMoves(faces, out);
    }
    return t;
  }

  // A contact on an edge of its face is put in the face across (the same point, that face's
  // normal: Q jumps) and the ascent goes on from there; the grasp it reaches replaces the one
  // before when its Q is higher. Each contact on an edge, each such edge, in turn; after a move
  // the search starts again, at most options_.hops times. A hop whose start the model cannot take
  // above the current Q within half the largest trust region (kHopCheckRegion) is given up after
  // its first model.
  void Hop(PolishResult* out) {
    const auto& adjacent = mesh_.neighbours();
    for (int round = 0; round < options_.hops; ++round) {
      bool moved = false;
      for (std::size_t i = 0; i < out->contacts.size() && !moved; ++i) {
        const SurfacePoint p = out->contacts[i];
        // Local edge e joins local vertices e and e + 1: on edge 0 alpha2 = 0, on edge 1
        // alpha1 + alpha2 = 1, on edge 2 alpha1 = 0.
        const double on[3] = {p.alpha2, 1.0 - p.alpha1 - p.alpha2, p.alpha1};
        for (int e = 0; e < 3 && !moved; ++e) {
          const int across = adjacent(p.face, e);
          if (on[e] > 1e-9 || across == kNoFace) continue;
          std::vector<SurfacePoint> hopped = out->contacts;
          hopped[i] = ProjectToFace(mesh_, across, p.Position(mesh_));
          if (!AllFinite(hopped)) continue;  // overflowed, as in Ascend
          if (options_.admissible && !options_.admissible(hopped)) continue;
          PolishResult sub;
          Ascend(hopped, out->q + options_.min_gain, &sub);
          internal::AddPolishWork(sub, out);
          if (!(sub.q > out->q + options_.min_gain)) continue;
          internal::AddPolishMoves(sub, out);
          ++out->crossings;  // the hop's own
          ++out->hops;
          out->contacts = sub.contacts;
          out->q = sub.q;
          moved = true;
        }
      }
      if (!moved) return;
    }
  }

  // The ascent from `start`, into *out (its contacts and Q only ever rise). target: when the
  // model at the start cannot promise to pass it within half the largest trust region, the ascent
  // ends there (a hop that cannot pay).
  PolishTermination Ascend(const std::vector<SurfacePoint>& start, double target,
                           PolishResult* result) {
    PolishResult& out = *result;
    const double size = mesh_.max_radius() > 0.0 ? mesh_.max_radius() : 1.0;
    double radius = options_.initial_radius * size;
    // In force closure with the facets near the nearest one: how near depends on the nearest
    // one's gradient.
    Evaluated x = Evaluate(At(start), &out, 0.0, [&](double q) {
      return target > q ? options_.max_radius * size : radius;
    });
    out.contacts = start;
    out.start_q = out.q = x.q;
    if (!x.has_gradient) return PolishTermination::kNoGradient;
    const int n = static_cast<int>(start.size());
    // The facets met so far (the nearest and its neighbours at each grasp kept), followed at the
    // current grasp; those within reach make the step's model.
    Followed facets;
    Follow(x, &facets);
    // What crossing an edge of its face cost each contact, as long as it is in that face. Q jumps
    // across an edge, as the contact's normal does, and the model, made in the faces the
    // contacts are in, does not see the jump: a free step that crossed and failed fell short of
    // its promise, and each edge it crossed keeps that shortfall and the step's largest move.
    // A later free step across the edge is worth its promise less the shortfall times the
    // square of its largest move over that one (a model's error shrinks so with the step; a
    // jump does not, and keeps such a step worth less than nothing). Across a sharp edge
    // (> 30 degrees) a failed crossing keeps the contact in its face.
    std::vector<EdgeCosts> costs(n);
    // The curvature of Q along the ascent (Update), for the steps near its end.
    internal::StepCurvature curvature;
    const int limit = step_limit_ > 0 ? step_limit_ : options_.max_iterations;
    while (out.iterations < limit) {
      ++out.iterations;
      // The model: Q near x is the least offset of the facets near the nearest one, each
      // linearised (outside force closure, the distance along its separating direction).
      internal::PolishModel model;
      model.gradients.push_back(x.gradient);
      model.offsets.push_back(0.0);
      const bool curved = options_.newton_below > 0.0;  // the curvature needs the facets' points
      if (curved) model.points.push_back(x.facet);
      const double reach = Reach(x, radius);
      if (x.q > 0.0) {
        struct Near {
          double offset;
          std::size_t index;  // in facets, once replaced by kept
        };
        std::vector<Near> near;
        Followed kept;
        for (std::size_t j = 0; j < facets.points.size(); ++j) {
          Facet f = facets.solved[j] ? std::move(facets.at[j]) : FacetAt(x, facets.points[j]);
          if (!f.valid) continue;
          const bool nearest = facets.points[j] == x.facet;
          kept.points.push_back(std::move(facets.points[j]));
          kept.solved.push_back(true);
          if (f.offset <= x.q + reach && !nearest) {
            near.push_back({f.offset, kept.points.size() - 1});
          }
          kept.at.push_back(std::move(f));
        }
        facets = std::move(kept);
        std::stable_sort(near.begin(), near.end(),
                         [](const Near& a, const Near& b) { return a.offset < b.offset; });
        for (const Near& f : near) {
          if (static_cast<int>(model.gradients.size()) >= options_.bundle_size) break;
          model.gradients.push_back(facets.at[f.index].gradient);
          model.offsets.push_back(std::max(0.0, f.offset - x.q));
          if (curved) model.points.push_back(facets.points[f.index]);
        }
      }
      // Two steps of the model: with every contact kept in its face (exact in the wrenches,
      // which are affine in a contact's position on a face), and with the contacts free to go
      // on into the faces beyond (the trace unfolds the step across each edge met; the model
      // knows nothing of the faces beyond, so that step is tried first only when the faces'
      // edges are what holds the first one back, and it is worth what the edges it crosses
      // have cost before).
      std::vector<bool> kept_in(n, true);
      internal::StepFrame frame;
      const internal::PolishStep confined =
          internal::SolveLinearStep(mesh_, x.contacts, x.normals, model, radius, kept_in, &frame);
      // Near the optimum (the linear step promises less than newton_below of Q), the step with
      // curvature on the linear step's active set goes first.
      internal::PolishStep newton;
      if (curvature.valid && x.q > 0.0 && confined.predicted > 0.0 &&
          confined.predicted < options_.newton_below * x.q) {
        newton = internal::SolveCurvedStep(frame, confined, curvature.B, radius);
      }
      bool may_leave = false;
      for (int i = 0; i < n; ++i) {
        kept_in[i] = costs[i].stay && costs[i].face == x.contacts[i].face;
        may_leave = may_leave || (!kept_in[i] && OnAnEdge(x.contacts[i], confined, i));
      }
      internal::PolishStep free;
      std::vector<TraceResult> traces(n);
      double worth = 0.0;  // the free step's promise less what its crossings cost before
      if (may_leave) {
        free = internal::SolveLinearStep(mesh_, x.contacts, x.normals, model, radius, kept_in);
        double cost = 0.0;
        for (int i = 0; i < n; ++i) {
          if (kept_in[i]) {
            traces[i].end = InFace(x.contacts[i], free.alpha.segment<2>(2 * i));
            continue;
          }
          const Eigen::Vector3d di = free.d.segment<3>(3 * i);
          traces[i] = TraceOnMesh(mesh_, x.contacts[i], di, di.norm());
          cost = std::max(cost, costs[i].Of(x.contacts[i].face, traces[i], free.largest));
        }
        worth = free.predicted - cost;
      }
      std::vector<const internal::PolishStep*> order;
      if (newton.predicted >= options_.min_gain) order.push_back(&newton);
      // The free step goes first when it promises more; when it is the only step left, it must
      // be worth trying (a step that keeps failing at an edge ends the ascent).
      if (may_leave && free.predicted > confined.predicted * (1.0 + 1e-3) + 1e-15 &&
          (worth >= options_.min_gain || confined.predicted >= options_.min_gain)) {
        order.push_back(&free);
      }
      if (confined.predicted >= options_.min_gain) order.push_back(&confined);
      // A smaller region cannot promise more (its steps are steps of this one).
      if (order.empty()) return PolishTermination::kConverged;
      if (out.iterations == 1 && target > x.q) {
        const internal::PolishStep widest = internal::SolveLinearStep(
            mesh_, x.contacts, x.normals, model, kHopCheckRegion * options_.max_radius * size,
            std::vector<bool>(n, false));
        if (!(x.q + widest.predicted > target)) return PolishTermination::kConverged;
      }
      const internal::PolishStep* taken = nullptr;
      int crossings = 0;
      bool boundary = false;
      Evaluated y;
      double largest = 0.0;
      for (const internal::PolishStep* step : order) {
        std::vector<SurfacePoint> trial(n);
        crossings = 0;
        boundary = false;
        largest = std::max(largest, step->largest);
        for (int i = 0; i < n; ++i) {
          if (step != &free) {
            trial[i] = InFace(x.contacts[i], step->alpha.segment<2>(2 * i));
            continue;
          }
          trial[i] = traces[i].end;
          crossings += traces[i].crossings;
          boundary = boundary || traces[i].stopped_at_boundary;
        }
        if (options_.admissible && !options_.admissible(trial)) continue;  // a step that failed
        // At coordinates beyond about 1e77 the step's geometry overflows (products of squared
        // lengths) and its coordinates can come out non-finite: a step that failed too.
        if (!AllFinite(trial)) continue;
        // Q at the trial, or for a step across edges an upper bound on it when that already
        // shows the step fails: crossing turns a contact's normal, and the followed facets' planes
        // through the turned wrenches (PlanesBound) often show the jump, for a fraction of an
        // evaluation.
        Evaluated at = At(trial);
        double trial_q = step == &free && x.q > 0.0
                             ? internal::PlanesBound(at.W, facets.points, quality_.metric,
                                                     model_.wrenches_per_contact())
                             : std::numeric_limits<double>::infinity();
        if (trial_q > x.q) {
          // The facets near y are found with its Q, for the next step's model; a step that did
          // not raise Q still tells which facets held it back, and they join those followed.
          y = Evaluate(std::move(at), &out, Reach(x, 2.0 * radius));
          if (!(y.q > x.q) && y.has_gradient) Follow(y, &facets);
          if (y.q > x.q) {
            taken = step;
            break;
          }
          trial_q = std::isnan(y.q) ? x.q : y.q;  // unevaluable: it gained nothing
        }
        if (step != &free) continue;
        for (int i = 0; i < n; ++i) {
          if (traces[i].crossings == 0) continue;
          const bool sharp = mesh_.face_normals()
                                 .row(traces[i].end.face)
                                 .dot(mesh_.face_normals().row(x.contacts[i].face)) < kCosSharp;
          costs[i].Failed(x.contacts[i].face, traces[i].first_edge, sharp,
                          free.predicted - (trial_q - x.q), free.largest);
        }
      }
      if (taken != nullptr) {
        ++out.accepted;
        out.crossings += crossings;
        out.boundary_stops += boundary ? 1 : 0;
        const double ratio = (y.q - x.q) / taken->predicted;
        if (ratio >= 0.75 && taken->on_boundary) {
          radius = std::min(2.0 * radius, options_.max_radius * size);
        } else if (ratio < 0.25) {
          radius *= 0.5;
        }
        if (options_.newton_below > 0.0) Update(x, y, frame, model, *taken, &curvature);
        x = std::move(y);
        out.contacts = x.contacts;
        out.q = x.q;
        if (!x.has_gradient) return PolishTermination::kNoGradient;
        facets.Moved();
        Follow(x, &facets);
      } else {
        radius = 0.5 * std::min(radius, largest);
        if (!(radius > 1e-12 * size)) return PolishTermination::kConverged;
      }
    }
    return PolishTermination::kIterationLimit;
  }

  // After the step `taken` from x to y: the damped BFGS update of the curvature (UpdateCurvature),
  // from the change of the Lagrangian's gradient, sum_f lambda_f G(f), with each function's facet
  // solved again at y (FacetAt). Made afresh when a contact changed face (the coordinates are
  // the faces'); left as it was when a facet no longer supports the hull at y.
  void Update(const Evaluated& x, const Evaluated& y, const internal::StepFrame& fr,
              const internal::PolishModel& model, const internal::PolishStep& taken,
              internal::StepCurvature* curvature) const {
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
      const Facet at = FacetAt(y, model.points[f]);
      if (!at.valid) return;
      change += taken.lambda(f) * (fr.G.col(f) - fr.T.transpose() * at.gradient);
    }
    const Eigen::VectorXd s = fr.T.transpose() * (y.positions - x.positions);
    internal::UpdateCurvature(s, change, curvature);
  }

  // Whether the step within the faces stops contact i on an edge of its face: only then can a
  // step into the faces beyond promise more.
  static bool OnAnEdge(const SurfacePoint& contact, const internal::PolishStep& confined, int i) {
    const SurfacePoint q = InFace(contact, confined.alpha.segment<2>(2 * i));
    return std::min({q.alpha1, q.alpha2, 1.0 - q.alpha1 - q.alpha2}) <= 1e-9;
  }

  static bool AllFinite(const std::vector<SurfacePoint>& contacts) {
    return std::all_of(contacts.begin(), contacts.end(), [](const SurfacePoint& p) {
      return std::isfinite(p.alpha1) && std::isfinite(p.alpha2);
    });
  }

  // p moved by d_alpha in its face, kept in the triangle (against rounding).
  static SurfacePoint InFace(const SurfacePoint& p, const Eigen::Vector2d& d_alpha) {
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

  // Adds x's nearest facet and the facets near it to those followed.
  static void Follow(const Evaluated& x, Followed* facets) {
    if (x.q <= 0.0) return;
    facets->Add(x.facet);
    for (const auto& points : x.near) facets->Add(points);
  }

 private:
  PolishResult Finish(PolishTermination t, PolishResult* out) const {
    Verify(out);
    out->termination = t;
    switch (t) {
      case PolishTermination::kConverged:
        out->message = "no step of at least " + std::to_string(options_.min_gain) +
                       " in Q within the trust region (a step across an edge counted at what"
                       " crossing it cost before)";
        break;
      case PolishTermination::kIterationLimit:
        out->message = "max_iterations = " + std::to_string(options_.max_iterations) +
                       " steps tried (the grasp is valid, possibly not yet a local optimum)";
        break;
      case PolishTermination::kNoGradient:
        out->message = std::isnan(out->q) ? "Q of the start cannot be evaluated (" + refused_ + ")"
                                          : "Q has no facet to follow (a lower-dimensional hull)";
        break;
    }
    return std::move(*out);
  }

  // The ascent ends where many facets tie, the kind of degenerate grasp at which the fast
  // evaluator has been seen to overstate Q. The end is evaluated again at positions moved by
  // 1e-9 of the mesh's size; when that disagrees with its Q, the qhull reference (kL1) decides,
  // and an end that the reference puts below the start gives way to the start.
  void Verify(PolishResult* out) const {
    if (out->accepted == 0 && out->hops == 0) return;  // the start, evaluated as given
    const int n = static_cast<int>(out->contacts.size());
    std::vector<Contact> contacts(n), moved(n);
    const double size = mesh_.max_radius() > 0.0 ? mesh_.max_radius() : 1.0;
    for (int i = 0; i < n; ++i) {
      contacts[i] = moved[i] = ContactAt(mesh_, out->contacts[i]);
      moved[i].p += 1e-9 * size * Eigen::Vector3d(1.0, 2.0, 3.0).normalized();
    }
    ++out->evaluations;
    double check = 0.0;
    try {
      check = EvaluateQuality(ContactWrenches(moved, model_), quality_).q;
    } catch (const InputError&) {
      ++out->unevaluable;  // (kLinf, Evaluate): the end's own Q stands, as below
      return;
    }
    if (std::abs(check - out->q) <= 1e-6 * std::max(1.0, std::abs(out->q))) return;
    // Under kLinf the reference would enumerate the Minkowski sum, which max_linf_points refuses.
    if (quality_.metric != Metric::kL1) return;
    QualityOptions reference = quality_;
    reference.evaluator = Evaluator::kQhull;
    ++out->evaluations;
    const double q = EvaluateQuality(ContactWrenches(contacts, model_), reference).q;
    if (std::abs(q - out->q) <= 1e-6 * std::max(1.0, std::abs(out->q))) return;
    out->overstated_q = out->q;
    out->q = q;
  }

  const TriangleMesh& mesh_;
  const GraspModel& model_;
  const PolishOptions& options_;
  internal::CornerNormals corners_;  // PolishOptions::smooth_steps
  bool blended_ = false;             // At: the wrenches with blended normals
  int step_limit_ = 0;               // > 0: the ascent's steps, instead of max_iterations
  QualityOptions quality_;
  std::vector<double>* values_ = nullptr;  // record_values: where Evaluate appends each Q
  std::string refused_;                    // why the first unevaluable grasp was refused
};

}  // namespace

bool PolishOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (!(initial_radius > 0.0) || !std::isfinite(initial_radius))
    why << "initial_radius must be finite and > 0, got " << initial_radius;
  else if (!(max_radius >= initial_radius) || !std::isfinite(max_radius))
    why << "max_radius must be finite and >= initial_radius, got " << max_radius;
  else if (!(min_gain > 0.0) || !std::isfinite(min_gain))
    why << "min_gain must be finite and > 0, got " << min_gain;
  else if (!(newton_below >= 0.0) || !std::isfinite(newton_below))
    why << "newton_below must be finite and >= 0, got " << newton_below;
  else if (max_iterations < 0)
    why << "max_iterations must be non-negative, got " << max_iterations;
  else if (bundle_size < 1)
    why << "bundle_size must be at least 1, got " << bundle_size;
  else if (hops < 0)
    why << "hops must be non-negative, got " << hops;
  else if (smooth_steps < 0)
    why << "smooth_steps must be non-negative (0: none), got " << smooth_steps;
  else
    return true;
  if (error) *error = why.str();
  return false;
}

const char* PolishTerminationName(PolishTermination t) {
  switch (t) {
    case PolishTermination::kConverged:
      return "converged";
    case PolishTermination::kIterationLimit:
      return "iteration_limit";
    case PolishTermination::kNoGradient:
      return "no_gradient";
  }
  return "?";
}

std::string PolishResult::BriefReport() const {
  std::ostringstream s;
  s << std::setprecision(6) << "q " << q << " from " << start_q << ", " << iterations << " steps ("
    << accepted << " accepted), " << evaluations << " evaluations, " << crossings
    << " edge crossings, " << hops << " hops, ";
  if (unevaluable > 0) s << unevaluable << " unevaluable, ";
  s << PolishTerminationName(termination);
  return s.str();
}

PolishResult PolishGrasp(const TriangleMesh& mesh, const GraspModel& model,
                         const std::vector<SurfacePoint>& start, const PolishOptions& options) {
  std::string error;
  if (!model.IsValid(&error)) throw InputError(error);
  if (!options.IsValid(&error)) throw InputError(error);
  if (start.empty()) throw InputError("PolishGrasp: no contacts");
  for (const SurfacePoint& p : start) p.Validate(mesh);
  return Polisher(mesh, model, options).Run(start);
}

}  // namespace trigrasp
