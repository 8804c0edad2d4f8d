#include "trigrasp/grasp/friction_cone.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "trigrasp/check.h"
#include "trigrasp/error.h"

namespace trigrasp {
namespace {

// A normal whose length is off by more than this is a caller's mistake, not rounding.
constexpr double kUnitTolerance = 1e-6;

std::string Format(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out.precision(17);
  out << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return out.str();
}

// cos and sin of theta_j = 2 pi j / m, computed once per thread and m: the planner builds cones
// for millions of contacts with the same m, and the table gives the same bits as computing them.
const std::vector<Eigen::Vector2d>& ConeAngles(int m) {
  thread_local int cached_m = 0;
  thread_local std::vector<Eigen::Vector2d> table;
  if (cached_m != m) {
    table.resize(m);
    for (int j = 0; j < m; ++j) {
      const double theta = 2.0 * M_PI * j / m;
      table[j] = Eigen::Vector2d(std::cos(theta), std::sin(theta));
    }
    cached_m = m;
  }
  return table;
}

}  // namespace

void TangentFrame(const Eigen::Vector3d& n, Eigen::Vector3d* t1, Eigen::Vector3d* t2) {
  // The axis least aligned with n (ties go to the lower index) keeps |n x e| >= sqrt(2/3), so
  // the normalisation below is always well conditioned.
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(n[k]) < std::abs(n[axis])) axis = k;
  }
  *t1 = n.cross(Eigen::Vector3d::Unit(axis)).normalized();
  *t2 = n.cross(*t1);  // t1 x t2 = t1 x (n x t1) = n for unit n, t1 perpendicular to n
}

Eigen::Matrix3Xd FrictionCone(const Eigen::Vector3d& n_in, double mu, int m) {
  Eigen::Matrix3Xd edges(3, std::max(m, 0));
  FrictionCone(n_in, mu, m, edges);
  return edges;
}

void FrictionCone(const Eigen::Vector3d& n_in, double mu, int m,
                  Eigen::Ref<Eigen::Matrix3Xd, 0, Eigen::OuterStride<>> edges) {
  if (!(mu >= 0.0 && mu <= kMaxMu)) {
    std::ostringstream out;
    out.precision(17);
    out << "mu must be in [0, " << kMaxMu << "], got " << mu;
    throw InputError(out.str());
  }
  if (m < 3 || m > kMaxConeEdges)
    throw InputError("m must be in [3, " + std::to_string(kMaxConeEdges) + "], got " +
                     std::to_string(m));
  if (!n_in.allFinite() || std::abs(n_in.norm() - 1.0) > kUnitTolerance) {
    throw InputError("contact normal must have unit length, got " + Format(n_in));
  }
  if (edges.cols() != m) {
    throw InputError("friction cone: " + std::to_string(edges.cols()) + " columns for " +
                     std::to_string(m) + " edges");
  }
  internal::WriteFrictionCone(n_in, mu, m, edges);
}

namespace internal {

void WriteFrictionCone(const Eigen::Vector3d& n_in, double mu, int m,
                       Eigen::Ref<Eigen::Matrix3Xd, 0, Eigen::OuterStride<>> edges) {
  TRIGRASP_CHECK(edges.cols() == m, "friction cone written into the wrong number of columns");
  Eigen::Vector3d t1, t2;
  TangentFrame(n_in, &t1, &t2);
  const std::vector<Eigen::Vector2d>& angles = ConeAngles(m);
  for (int j = 0; j < m; ++j) {
    edges.col(j) = n_in + mu * (angles[j].x() * t1 + angles[j].y() * t2);
  }
}

}  // namespace internal
}  // namespace trigrasp
