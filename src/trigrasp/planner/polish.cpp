// The polish (PolishGrasp): its options, its stages around the ascent (the ascent on blended
// normals before it, the hops after it, the check of its end) and its report. The ascent and its
// phases are in internal/polish_ascent.cpp, the evaluations they share in
// internal/polish_evaluation.cpp (the class: internal/polisher.h).
#include "trigrasp/planner/polish.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "trigrasp/error.h"
#include "trigrasp/planner/internal/polish_counts.h"
#include "trigrasp/planner/internal/polisher.h"

namespace trigrasp {
namespace internal {

Polisher::Polisher(const TriangleMesh& mesh, const GraspModel& model, const PolishOptions& options)
    : mesh_(mesh), model_(model), options_(options), corners_(mesh, kCosSharp) {
  quality_.metric = options.metric;
  quality_.group_size = model.wrenches_per_contact();
}

PolishResult Polisher::Run(const std::vector<SurfacePoint>& start) {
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
PolishTermination Polisher::BlendedThenAscend(const std::vector<SurfacePoint>& start,
                                              PolishResult* out) {
  const GraspState x = Evaluate(WrenchesAt(start), out);
  out->contacts = start;
  out->start_q = out->q = x.q;
  if (std::isnan(x.q)) return PolishTermination::kNoGradient;
  // Both ascents' starts and a step (PolishOptions::max_evaluations).
  if (!Affords(2 + kTrialsPerStep)) return PolishTermination::kEvaluationLimit;
  PolishResult blended;
  blended_ = true;
  step_limit_ = options_.smooth_steps;
  ++reserve_;  // the next ascent's start
  Ascend(start, -std::numeric_limits<double>::infinity(), &blended);
  --reserve_;
  blended_ = false;
  step_limit_ = 0;
  PolishResult faces;
  const PolishTermination t =
      Ascend(blended.contacts, -std::numeric_limits<double>::infinity(), &faces);
  AddPolishWork(blended, out);
  AddPolishWork(faces, out);
  out->smooth_iterations += blended.iterations;
  if (faces.q > out->q) {
    out->contacts = faces.contacts;
    out->q = faces.q;
    AddPolishMoves(blended, out);
    AddPolishMoves(faces, out);
  }
  return t;
}

// A contact on an edge of its face is put in the face across (the same point, that face's
// normal: Q jumps) and the ascent goes on from there; the grasp it reaches replaces the one
// before when its Q is higher. Each contact on an edge, each such edge, in turn; after a move
// the search starts again, at most options_.hops times. A hop whose start the model cannot take
// above the current Q within half the largest trust region (kHopCheckRegion) is given up after
// its first model.
void Polisher::Hop(PolishResult* out) {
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
        if (!Affords(1 + kTrialsPerStep) || Late()) return;  // the hop's start and a step
        PolishResult sub;
        Ascend(hopped, out->q + options_.min_gain, &sub);
        AddPolishWork(sub, out);
        if (!(sub.q > out->q + options_.min_gain)) continue;
        AddPolishMoves(sub, out);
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

PolishResult Polisher::Finish(PolishTermination t, PolishResult* out) const {
  Verify(out);
  // The bound stopped an ascent or a hop (the first ascent may have ended on its own before).
  if (limited_ && t != PolishTermination::kNoGradient) t = PolishTermination::kEvaluationLimit;
  if (timed_out_ && t != PolishTermination::kNoGradient) t = PolishTermination::kTimeLimit;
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
    case PolishTermination::kTimeLimit:
      out->message =
          "the time limit passed before the next step or hop (the grasp is valid, possibly not "
          "yet a local optimum)";
      break;
    case PolishTermination::kEvaluationLimit:
      out->message = "max_evaluations = " + std::to_string(options_.max_evaluations) +
                     " left too few evaluations for the next step or hop (the grasp is valid, "
                     "possibly not yet a local optimum)";
      break;
  }
  return std::move(*out);
}

// The ascent ends where many facets tie, the kind of degenerate grasp at which the fast
// evaluator has been seen to overstate Q. The end is evaluated again at positions moved by
// 1e-9 of the mesh's size; when that disagrees with its Q, the qhull reference (kL1) decides,
// and an end that the reference puts below the start gives way to the start.
void Polisher::Verify(PolishResult* out) const {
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

}  // namespace internal

bool PolishOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (!(initial_radius > 0.0) || !std::isfinite(initial_radius))
    why << "initial_radius must be finite and > 0, got " << initial_radius;
  else if (!(max_radius >= initial_radius) || !std::isfinite(max_radius))
    why << "max_radius must be finite and >= initial_radius, got " << max_radius;
  else if (!(min_gain > 0.0) || !std::isfinite(min_gain))
    why << "min_gain must be finite and > 0, got " << min_gain;
  else if (!(bfgs_switch_threshold >= 0.0) || !std::isfinite(bfgs_switch_threshold))
    why << "bfgs_switch_threshold must be finite and >= 0, got " << bfgs_switch_threshold;
  else if (max_iterations < 0)
    why << "max_iterations must be non-negative, got " << max_iterations;
  else if (bundle_size < 1)
    why << "bundle_size must be at least 1, got " << bundle_size;
  else if (hops < 0)
    why << "hops must be non-negative, got " << hops;
  else if (smooth_steps < 0)
    why << "smooth_steps must be non-negative (0: none), got " << smooth_steps;
  else if (max_evaluations < 0 || (max_evaluations > 0 && max_evaluations < kMinPolishEvaluations))
    why << "max_evaluations must be 0 (no bound) or at least " << kMinPolishEvaluations
        << " (the start, a step of up to 3 evaluations and the end's check of up to 2), got "
        << max_evaluations;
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
    case PolishTermination::kEvaluationLimit:
      return "evaluation_limit";
    case PolishTermination::kTimeLimit:
      return "time_limit";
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
  return internal::Polisher(mesh, model, options).Run(start);
}

}  // namespace trigrasp
