#include "trigrasp/quality/quality_gradient.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "trigrasp/error.h"
#include "trigrasp/quality/internal/validate_input.h"
#include "trigrasp/quality/min_norm_point.h"

namespace trigrasp {

namespace {

// Wrenches whose support value is within this (times the wrenches' scale) of their group's
// largest count as on the facet.
constexpr double kActiveTolerance = 1e-9;
// The weights must reproduce the nearest point to this (times the scale).
constexpr double kResidualTolerance = 1e-7;
// kLinf: at most this many Minkowski points on one facet (the product of the contacts' ties).
constexpr std::size_t kMaxFacetPoints = 4096;

// The points of the hull that attain its support value in direction u: the active wrenches (kL1)
// or the sums of one active wrench per contact (kLinf, the Minkowski points), each as the columns
// it sums. False (and *why) when there are more than kMaxFacetPoints.
bool SupportingMembers(const Wrenches& W, const Wrench& u, const QualityOptions& options,
                       std::vector<std::vector<int>>* members_out, std::string* why) {
  const int n = static_cast<int>(W.cols());
  const int group = options.metric == Metric::kLinf ? options.group_size : n;
  const int groups = n / group;
  const double scale = std::max(W.colwise().norm().maxCoeff(), 1e-300);
  const Eigen::RowVectorXd s = u.transpose() * W;

  // The active wrenches of each group: those that attain the group's support value.
  std::vector<int> active;
  std::vector<int> group_of;
  for (int k = 0; k < groups; ++k) {
    const double top = s.segment(k * group, group).maxCoeff();
    for (int j = k * group; j < (k + 1) * group; ++j) {
      if (s(j) >= top - kActiveTolerance * scale) {
        active.push_back(j);
        group_of.push_back(k);
      }
    }
  }
  std::vector<std::vector<int>>& members = *members_out;  // the columns each point sums
  members.clear();
  if (options.metric == Metric::kL1) {
    for (const int k : active) members.push_back({k});
  } else {
    members.push_back({});
    for (int k = 0; k < groups; ++k) {
      std::vector<std::vector<int>> next;
      for (const std::vector<int>& m : members) {
        for (std::size_t j = 0; j < active.size(); ++j) {
          if (group_of[j] != k) continue;
          next.push_back(m);
          next.back().push_back(active[j]);
        }
      }
      members.swap(next);
      if (members.size() > kMaxFacetPoints) {
        *why = "the facet has more than " + std::to_string(kMaxFacetPoints) + " points";
        return false;
      }
    }
  }
  return true;
}

// QualityGradientOf on validated wrenches whose largest entry is about 1.
QualityGradient GradientOf(const Wrenches& W, const QualityResult& result,
                           const QualityOptions& options) {
  QualityGradient g;
  g.dq_dw = Wrenches::Zero(6, W.cols());
  if (!result.has_facet) {
    g.why = "the result has no facet (lower-dimensional hull or below the cutoff)";
    return g;
  }
  const Wrench& u = result.facet_normal;
  const double scale = std::max(W.colwise().norm().maxCoeff(), 1e-300);
  // The nearest point d u is a convex combination of the facet's points. MinNormPoint of those
  // points shifted by -d u finds the weights (>= 0, summing to 1) whatever the number of ties:
  // its minimum-norm point is then the origin.
  std::vector<std::vector<int>> members;
  if (!SupportingMembers(W, u, options, &members, &g.why)) return g;
  const int a = static_cast<int>(members.size());
  Eigen::Matrix<double, 6, Eigen::Dynamic> P(6, a);
  for (int j = 0; j < a; ++j) {
    Wrench point = -result.facet_offset * u;
    for (const int k : members[j]) point += W.col(k);
    P.col(j) = point / scale;
  }
  const MinNormPointResult mnp = MinNormPoint(P);
  if (!(mnp.distance <= kResidualTolerance)) {
    g.why = "the facet's points do not reach the nearest point (by " +
            std::to_string(mnp.distance * scale) + ")";
    return g;
  }
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(W.cols());
  for (std::size_t j = 0; j < mnp.active.size(); ++j) {
    for (const int k : members[mnp.active[j]]) weight(k) += mnp.weights[j];
    g.facet_points.push_back(members[mnp.active[j]]);
  }
  for (int k = 0; k < W.cols(); ++k) {
    if (weight(k) == 0.0) continue;
    g.dq_dw.col(k) = weight(k) * u;
    g.active.push_back(k);
  }
  g.valid = true;
  return g;
}

}  // namespace

std::vector<std::vector<int>> SupportingPoints(const Wrenches& W, const Wrench& normal,
                                               const QualityOptions& options) {
  internal::ValidateQualityInput(W, options);
  std::vector<std::vector<int>> members;
  std::string why;
  if (!SupportingMembers(W, normal, options, &members, &why)) members.clear();
  return members;
}

QualityGradient QualityGradientOf(const Wrenches& W, const QualityResult& result,
                                  const QualityOptions& options) {
  internal::ValidateQualityInput(W, options);
  // dQ/dW is homogeneous of degree 0: the gradient of the scaled set is the gradient of W.
  const internal::UnitScaled unit(W);
  return GradientOf(unit.wrenches(), unit.Scale(result), options);
}

std::vector<Eigen::Vector3d> ContactPositionGradient(const Wrenches& W, const Wrenches& dq_dw,
                                                     int per_contact, double torque_scale) {
  if (per_contact < 1 || W.cols() % per_contact != 0 || dq_dw.cols() != W.cols()) {
    throw InputError("ContactPositionGradient: " + std::to_string(W.cols()) +
                     " wrenches are not whole contacts of " + std::to_string(per_contact) +
                     " wrenches");
  }
  const int contacts = static_cast<int>(W.cols()) / per_contact;
  std::vector<Eigen::Vector3d> grad(contacts, Eigen::Vector3d::Zero());
  for (int k = 0; k < W.cols(); ++k) {
    const Eigen::Vector3d f = W.col(k).head<3>();
    const Eigen::Vector3d g = dq_dw.col(k).tail<3>();
    grad[k / per_contact] += f.cross(g) / torque_scale;
  }
  return grad;
}

}  // namespace trigrasp
