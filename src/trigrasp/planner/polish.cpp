// Joint refinement: a trust-region ascent of Q over all contacts, on the mesh.
#include "trigrasp/planner/polish.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "trigrasp/error.h"
#include "trigrasp/mesh/trace.h"
#include "trigrasp/quality/min_norm_point.h"
#include "trigrasp/quality/quality_gradient.h"

namespace trigrasp {

namespace {

// One evaluated grasp: its Q and the gradient of the facet nearest the origin, per contact in
// its face's plane, stacked as a 3n vector beside the stacked positions.
struct Evaluated {
  std::vector<SurfacePoint> contacts;
  double q = 0.0;
  bool has_gradient = false;
  Eigen::VectorXd gradient;
  Eigen::VectorXd positions;
  Wrenches W;
  std::vector<Eigen::Vector3d> normals;
  std::vector<std::vector<int>> facet;  // the nearest facet's points (QualityGradient)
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
constexpr std::size_t kMaxFacets = 16;

class Polisher {
 public:
  Polisher(const TriangleMesh& mesh, const GraspModel& model, const PolishOptions& options)
      : mesh_(mesh), model_(model), options_(options) {
    quality_.metric = options.metric;
    quality_.group_size = model.wrenches_per_contact();
  }

  Evaluated Evaluate(const std::vector<SurfacePoint>& contacts, long* evaluations) const {
    const int n = static_cast<int>(contacts.size());
    const int m = model_.wrenches_per_contact();
    Evaluated e;
    e.contacts = contacts;
    Wrenches& W = e.W;
    W.resize(6, n * m);
    Wrenches block;
    std::vector<Eigen::Vector3d>& normals = e.normals;
    normals.resize(n);
    e.positions.resize(3 * n);
    for (int i = 0; i < n; ++i) {
      const Contact c = ContactAt(mesh_, contacts[i]);
      internal::ContactWrenchesOfValidModel(c, model_, &block);
      W.middleCols(i * m, m) = block;
      normals[i] = c.n_out;
      e.positions.segment<3>(3 * i) = c.p;
    }
    const QualityResult r = EvaluateQuality(W, quality_);
    ++*evaluations;
    if (values_ != nullptr) values_->push_back(r.q);
    e.q = r.q;
    const QualityGradient g = QualityGradientOf(W, r, quality_);
    if (!g.valid) return e;
    e.gradient = TangentGradient(e, g.dq_dw);
    e.facet = g.facet_points;
    e.has_gradient = true;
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
    const int k = static_cast<int>(points.size());
    Eigen::Matrix<double, 6, Eigen::Dynamic> P(6, k);
    for (int j = 0; j < k; ++j) {
      P.col(j).setZero();
      for (const int c : points[j]) P.col(j) += e.W.col(c);
    }
    Eigen::VectorXd lambda = Eigen::VectorXd::Ones(1);
    Wrench x = P.col(0);
    if (k > 1) {
      const Eigen::MatrixXd D = P.rightCols(k - 1).colwise() - P.col(0);
      const Eigen::VectorXd c = D.completeOrthogonalDecomposition().solve(-P.col(0));
      x = P.col(0) + D * c;
      lambda.resize(k);
      lambda(0) = 1.0 - c.sum();
      lambda.tail(k - 1) = c;
    }
    f.offset = x.norm();
    if (!(f.offset > 0.0)) return f;
    const Wrench u = x / f.offset;
    const Eigen::RowVectorXd s = u.transpose() * e.W;
    const double scale = e.W.colwise().norm().maxCoeff();
    double support = 0.0;
    if (quality_.metric == Metric::kL1) {
      support = s.maxCoeff();
    } else {
      const int w = model_.wrenches_per_contact();
      for (int i = 0; i * w < s.size(); ++i) {
        support += s.segment(i * w, w).maxCoeff();
      }
    }
    if (support > f.offset + 1e-9 * scale) return f;  // no longer a facet
    Wrenches dq_dw = Wrenches::Zero(6, e.W.cols());
    for (int j = 0; j < k; ++j) {
      for (const int c : points[j]) dq_dw.col(c) += lambda(j) * u;
    }
    f.gradient = TangentGradient(e, dq_dw);
    f.valid = true;
    return f;
  }

  // The smallest vector in the convex hull of the bundle's gradients: the steepest ascent of
  // their minimum (a quadratic program over the simplex, solved exactly by Wolfe's algorithm).
  static Eigen::VectorXd AscentDirection(const std::vector<Eigen::VectorXd>& bundle) {
    const int k = static_cast<int>(bundle.size());
    if (k == 1) return bundle[0];
    Eigen::MatrixXd G(bundle[0].size(), k);
    for (int j = 0; j < k; ++j) G.col(j) = bundle[j];
    return MinNormPointN(G).point;
  }

  PolishResult Run(const std::vector<SurfacePoint>& start) {
    PolishResult out;
    values_ = options_.record_values ? &out.evaluated_q : nullptr;
    Evaluated x = Evaluate(start, &out.evaluations);
    out.contacts = start;
    out.start_q = out.q = x.q;
    if (!x.has_gradient) return Finish(PolishTermination::kNoGradient, &out);
    const int n = static_cast<int>(start.size());
    const double size = mesh_.max_radius() > 0.0 ? mesh_.max_radius() : 1.0;
    double radius = options_.initial_radius * size;
    // In force closure: the facets met so far (the nearest facets of the grasps tried), followed
    // at the current grasp; those within reach of the nearest one shape the ascent direction.
    std::vector<std::vector<std::vector<int>>> facets{x.facet};
    std::vector<Hold> held(n);
    while (out.iterations < options_.max_iterations) {
      ++out.iterations;
      // The gradients that shape the direction: the nearest facet's, then (in force closure)
      // the followed facets whose offset the step could reach, nearest first.
      std::vector<Eigen::VectorXd> bundle{x.gradient};
      // A step of the trust region's size changes the nearest offset by up to radius |g|; the
      // facets that close could become the nearest.
      const double reach = radius * x.gradient.norm();
      if (x.q > 0.0) {
        std::vector<std::pair<double, Eigen::VectorXd>> near;
        std::vector<std::vector<std::vector<int>>> kept;
        for (const auto& points : facets) {
          const Facet f = FacetAt(x, points);
          if (!f.valid) continue;
          kept.push_back(points);
          if (f.offset <= x.q + reach && points != x.facet) near.emplace_back(f.offset, f.gradient);
        }
        facets.swap(kept);
        std::stable_sort(near.begin(), near.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        for (const auto& f : near) {
          if (static_cast<int>(bundle.size()) >= options_.bundle_size) break;
          bundle.push_back(f.second);
        }
      }
      // Contacts held to an edge of their face (a crossing there did not raise Q) are released
      // when they left that face or the free direction points back into it.
      const Eigen::VectorXd free = AscentDirection(bundle);
      for (int i = 0; i < n; ++i) {
        if (held[i].edge < 0) continue;
        if (x.contacts[i].face != held[i].face ||
            free.segment<3>(3 * i).dot(EdgeNormal(x.contacts[i], held[i].edge)) <= 0.0) {
          held[i].edge = -1;
        }
      }
      Step step = Direction(bundle, held, radius);
      if (!(step.predicted >= options_.min_gain)) {
        // Nearby facets may cancel out; a smaller region keeps only the nearest.
        if (bundle.size() > 1 && radius > 1e-12 * size) {
          radius *= 0.5;
          continue;
        }
        return Finish(PolishTermination::kConverged, &out);
      }
      // The step as traced over the mesh. When it crossed an edge and did not raise Q, the
      // contacts that crossed are held to their faces (their parts of the gradients lose the
      // component across the edge met) and the direction of that projected bundle is tried with
      // every contact kept in its face: at a crease the optimum is often on the edge.
      int crossings = 0;
      bool boundary = false;
      Evaluated y;
      for (const bool within_face : {false, true}) {
        std::vector<SurfacePoint> trial(n);
        std::vector<int> met(n, -1);
        crossings = 0;
        boundary = false;
        for (int i = 0; i < n; ++i) {
          const Eigen::Vector3d di = step.d.segment<3>(3 * i);
          const TraceResult t =
              TraceOnMesh(mesh_, x.contacts[i], di, step.scale * di.norm(), within_face);
          trial[i] = t.end;
          met[i] = t.crossings > 0 ? t.first_edge : -1;
          crossings += t.crossings;
          boundary = boundary || t.stopped_at_boundary;
        }
        if (options_.admissible && !options_.admissible(trial)) {  // refused: a step that failed
          y = Evaluated{};
          y.q = -std::numeric_limits<double>::infinity();
          break;
        }
        y = Evaluate(trial, &out.evaluations);
        if (y.has_gradient && y.q > 0.0) AddFacet(y.facet, &facets);
        if (y.q > x.q || within_face || crossings == 0) break;
        for (int i = 0; i < n; ++i) {
          if (met[i] >= 0) held[i] = Hold{x.contacts[i].face, met[i]};
        }
        step = Direction(bundle, held, radius);
        if (!(step.predicted > 0.0)) break;
      }
      if (y.q > x.q) {
        ++out.accepted;
        out.crossings += crossings;
        out.boundary_stops += boundary ? 1 : 0;
        if (y.q - x.q >= 0.5 * step.predicted) {
          radius = std::min(2.0 * radius, options_.max_radius * size);
        }
        x = std::move(y);
        out.contacts = x.contacts;
        out.q = x.q;
        if (!x.has_gradient) return Finish(PolishTermination::kNoGradient, &out);
      } else {
        radius *= 0.5;
      }
    }
    return Finish(PolishTermination::kIterationLimit, &out);
  }

  // A contact held to an edge of its face, and a step: direction, its scale (the largest
  // contact moves `radius`) and the gain the linear model promises.
  struct Hold {
    int face = -1;
    int edge = -1;
  };
  struct Step {
    Eigen::VectorXd d;
    double scale = 0.0;
    double predicted = 0.0;
  };

  // The ascent direction of the bundle with the held contacts' parts of every gradient
  // projected onto their edge.
  Step Direction(std::vector<Eigen::VectorXd> bundle, const std::vector<Hold>& held,
                 double radius) const {
    const int n = static_cast<int>(held.size());
    for (int i = 0; i < n; ++i) {
      if (held[i].edge < 0) continue;
      const Eigen::Vector3d across = EdgeNormal(SurfacePoint{held[i].face, 0.0, 0.0}, held[i].edge);
      for (Eigen::VectorXd& g : bundle) {
        g.segment<3>(3 * i) -= g.segment<3>(3 * i).dot(across) * across;
      }
    }
    Step s;
    s.d = AscentDirection(bundle);
    double largest = 0.0;
    for (int i = 0; i < n; ++i) largest = std::max(largest, s.d.segment<3>(3 * i).norm());
    if (largest > 0.0) {
      s.scale = radius / largest;
      s.predicted = s.scale * s.d.squaredNorm();
    }
    return s;
  }

  // The unit vector in the plane of p's face, across its local edge `edge`.
  Eigen::Vector3d EdgeNormal(const SurfacePoint& p, int edge) const {
    const auto& V = mesh_.vertices();
    const auto& F = mesh_.faces();
    const Eigen::Vector3d a = V.row(F(p.face, edge)), b = V.row(F(p.face, (edge + 1) % 3));
    const Eigen::Vector3d n = mesh_.face_normals().row(p.face);
    return (b - a).cross(n).normalized();
  }

  void AddFacet(const std::vector<std::vector<int>>& points,
                std::vector<std::vector<std::vector<int>>>* facets) const {
    if (std::find(facets->begin(), facets->end(), points) != facets->end()) return;
    facets->push_back(points);
    if (facets->size() > kMaxFacets) facets->erase(facets->begin());
  }

 private:
  PolishResult Finish(PolishTermination t, PolishResult* out) const {
    Verify(out);
    out->termination = t;
    switch (t) {
      case PolishTermination::kConverged:
        out->message = "no step of at least " + std::to_string(options_.min_gain) +
                       " in Q within the trust region";
        break;
      case PolishTermination::kIterationLimit:
        out->message = "max_iterations = " + std::to_string(options_.max_iterations) +
                       " steps tried (the grasp is valid, possibly not yet a local optimum)";
        break;
      case PolishTermination::kNoGradient:
        out->message = "Q has no facet to follow (a lower-dimensional hull)";
        break;
    }
    return std::move(*out);
  }

  // The ascent ends where many facets tie, the kind of degenerate grasp at which the fast
  // evaluator has been seen to overstate Q. The end is evaluated again at positions moved by
  // 1e-9 of the mesh's size; when that disagrees with its Q, the qhull reference (kL1) decides,
  // and an end that the reference puts below the start gives way to the start.
  void Verify(PolishResult* out) const {
    if (out->accepted == 0) return;
    const int n = static_cast<int>(out->contacts.size());
    std::vector<Contact> contacts(n), moved(n);
    const double size = mesh_.max_radius() > 0.0 ? mesh_.max_radius() : 1.0;
    for (int i = 0; i < n; ++i) {
      contacts[i] = moved[i] = ContactAt(mesh_, out->contacts[i]);
      moved[i].p += 1e-9 * size * Eigen::Vector3d(1.0, 2.0, 3.0).normalized();
    }
    ++out->evaluations;
    const double check = EvaluateQuality(ContactWrenches(moved, model_), quality_).q;
    if (std::abs(check - out->q) <= 1e-6 * std::max(1.0, std::abs(out->q))) return;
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
  QualityOptions quality_;
  std::vector<double>* values_ = nullptr;  // record_values: where Evaluate appends each Q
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
  else if (max_iterations < 0)
    why << "max_iterations must be non-negative, got " << max_iterations;
  else if (bundle_size < 1)
    why << "bundle_size must be at least 1, got " << bundle_size;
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
    << " edge crossings, " << PolishTerminationName(termination);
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
