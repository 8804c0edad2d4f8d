// The polish's evaluations (Polisher): a grasp's wrenches, its Q with the facets near the nearest
// one and their gradients in the contacts' positions, and a followed facet's plane at a grasp.
#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "trigrasp/error.h"
#include "trigrasp/internal/hull_facets.h"
#include "trigrasp/planner/internal/polisher.h"
#include "trigrasp/quality/quality_gradient.h"

namespace trigrasp::internal {

// The grasp at `contacts`, not yet evaluated: its wrenches, normals and positions (normals:
// the faces'; the wrenches' are blended across the faces in the ascent on blended normals).
GraspState Polisher::WrenchesAt(const std::vector<SurfacePoint>& contacts) {
  const int n = static_cast<int>(contacts.size());
  const int m = model_.wrenches_per_contact();
  GraspState e;
  e.contacts = contacts;
  e.W.resize(6, n * m);
  e.normals.resize(n);
  e.positions.resize(3 * n);
  Wrenches block;
  for (int i = 0; i < n; ++i) {
    Contact c = ContactAt(mesh_, contacts[i]);
    e.normals[i] = c.n_out;
    if (blended_) c.n_out = corners_.At(contacts[i]);
    ContactWrenchesOfValidModel(c, model_, &block);
    e.W.middleCols(i * m, m) = block;
    e.positions.segment<3>(3 * i) = c.p;
  }
  return e;
}

// Q of grasp e (WrenchesAt); width > 0: the facets up to width beyond the nearest are found too;
// with radius_at, those within MaxOffsetChange(e, radius_at(Q)) of it, which the evaluation's own
// gradient decides.
// Counted in out. A grasp whose Q the library cannot evaluate (every path of the fast evaluator
// met a degeneracy and its fallback refused it: under kLinf the reference enumerates the
// Minkowski sum, and 4 contacts of 8 edges are 8^4 points, more than max_linf_points) has Q NaN
// and no gradient, and counts as unevaluable.
GraspState Polisher::Evaluate(GraspState e, PolishResult* out, double width,
                              const std::function<double(double)>& radius_at) {
  const Wrenches& W = e.W;
  // The search for facets near the nearest is bounded by their count (kNearFacets): every
  // facet's offset is below the largest wrench's norm.
  if (radius_at) width = 2.0 * W.colwise().norm().maxCoeff();
  ++out->evaluations;
  ++spent_;
  FacetsNearNearest near;
  QualityResult r;
  try {
    r = QualityWithFacetsNear(W, quality_, width, kNearFacets, &near);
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
  const double limit = radius_at ? r.q + MaxOffsetChange(e, radius_at(r.q))
                                 : std::numeric_limits<double>::infinity();
  for (std::size_t f = 1; f < near.normals.size(); ++f) {
    if (near.offsets[f] > limit) break;  // nearest first
    std::vector<std::vector<int>> points = SupportingPoints(W, near.normals[f], quality_);
    if (!points.empty()) e.near.push_back(std::move(points));
  }
  return e;
}

// dQ/dp of every contact in its face's plane, stacked.
Eigen::VectorXd Polisher::TangentGradient(const GraspState& e, const Wrenches& dq_dw) const {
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
FacetPlane Polisher::FacetPlaneAt(const GraspState& e,
                                  const std::vector<std::vector<int>>& points) const {
  FacetPlane f;
  const AffineFoot foot = NearestOnAffineHull(e.W, points);
  const Eigen::VectorXd& lambda = foot.weights;
  const int k = static_cast<int>(points.size());
  f.offset = foot.point.norm();
  if (!(f.offset > 0.0)) return f;
  const Wrench u = foot.point / f.offset;
  const double scale = e.W.colwise().norm().maxCoeff();
  const double support = HullSupport(e.W, u, quality_.metric, model_.wrenches_per_contact());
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
double Polisher::MaxOffsetChange(const GraspState& x, double radius) const {
  double reach = 0.0;
  const int n = static_cast<int>(x.contacts.size());
  for (int i = 0; i < n; ++i) reach += x.gradient.segment<3>(3 * i).norm();
  return 2.0 * std::sqrt(2.0) * radius * reach;
}

bool Polisher::Late() {
  if (!deadline_ || std::chrono::steady_clock::now() < *deadline_) return false;
  timed_out_ = true;
  return true;
}

bool Polisher::Affords(long evaluations) {
  if (options_.max_evaluations <= 0 ||
      spent_ + evaluations + reserve_ <= options_.max_evaluations) {
    return true;
  }
  limited_ = true;
  return false;
}

}  // namespace trigrasp::internal
