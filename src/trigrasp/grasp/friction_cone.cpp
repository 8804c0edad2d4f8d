#include "trigrasp/grasp/friction_cone.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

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
  if (!(std::isfinite(mu) && mu >= 0.0)) {
    std::ostringstream out;
    out.precision(17);
    out << "friction coefficient mu must be finite and >= 0, got " << mu;
    throw InputError(out.str());
  }
  if (m < 3) throw InputError("cone edges m must be >= 3, got " + std::to_string(m));
  if (!n_in.allFinite() || std::abs(n_in.norm() - 1.0) > kUnitTolerance) {
    throw InputError("contact normal must have unit length, got " + Format(n_in));
  }
  Eigen::Vector3d t1, t2;
  TangentFrame(n_in, &t1, &t2);
  Eigen::Matrix3Xd edges(3, m);
  for (int j = 0; j < m; ++j) {
    const double theta = 2.0 * M_PI * j / m;
    edges.col(j) = n_in + mu * (std::cos(theta) * t1 + std::sin(theta) * t2);
  }
  return edges;
}

}  // namespace trigrasp
