#include "smooth_ipopt/project.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "smooth_ipopt/patch_point.h"

namespace trigrasp::smooth {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kBezierGrid = 16;

struct PointResidual {
  PointResidual(const Patch& patch, const Eigen::Vector3d& q) : patch_(patch), q_(q) {}
  template <typename T>
  bool operator()(const T* uv, T* residual) const {
    T p[3];
    PatchPoint(patch_, uv, p);
    for (int k = 0; k < 3; ++k) residual[k] = p[k] - q_[k];
    return true;
  }
  const Patch& patch_;
  const Eigen::Vector3d q_;
};

// Wraps a periodic angle into [lower, upper) when the range is a full turn or more, so that the
// closed form lands in the box.
double WrapInto(double angle, double lower, double upper) {
  if (!std::isfinite(lower) || !std::isfinite(upper)) return angle;
  const double mid = 0.5 * (lower + upper);
  return angle - 2.0 * kPi * std::round((angle - mid) / (2.0 * kPi));
}

// The angle of [lower, upper] nearest to `angle` around the circle: WrapInto puts it within half
// a turn of the range's middle, so of the two ends the nearer one is the nearer around the circle.
double NearestAngle(double angle, double lower, double upper) {
  return std::clamp(WrapInto(angle, lower, upper), lower, upper);
}

Eigen::Vector2d InitialGuess(const Patch& patch, const Eigen::Vector3d& q) {
  switch (patch.kind) {
    case PatchKind::kPlane: {
      const Eigen::Vector3d d = q - patch.point;
      return Eigen::Vector2d(d.dot(patch.t1), d.dot(patch.t2));
    }
    case PatchKind::kCylinder: {
      const Eigen::Vector3d d = q - patch.axis_point;
      const double h = d.dot(patch.axis_direction);
      const double angle = std::atan2(d.dot(patch.e2), d.dot(patch.e1));
      return Eigen::Vector2d(WrapInto(angle, patch.lower[0], patch.upper[0]), h);
    }
    case PatchKind::kSphere: {
      const Eigen::Vector3d d = q - patch.center;
      const double r = d.norm();
      if (r == 0.0) return Eigen::Vector2d(0.5 * (patch.lower[0] + patch.upper[0]), 0.0);
      return Eigen::Vector2d(std::acos(std::clamp(d.z() / r, -1.0, 1.0)),
                             WrapInto(std::atan2(d.y(), d.x()), patch.lower[1], patch.upper[1]));
    }
    case PatchKind::kBezier: {
      Eigen::Vector2d best(0.5, 0.5);
      double best_d = std::numeric_limits<double>::infinity();
      for (int i = 0; i <= kBezierGrid; ++i) {
        for (int j = 0; j <= kBezierGrid; ++j) {
          const Eigen::Vector2d uv(double(i) / kBezierGrid, double(j) / kBezierGrid);
          const double d = (patch.Point(uv) - q).squaredNorm();
          if (d < best_d) {
            best_d = d;
            best = uv;
          }
        }
      }
      return best;
    }
  }
  return Eigen::Vector2d::Zero();
}

// The nearest point of the parameter box where the squared distance separates. Cylinder:
// (height - h)^2 plus a term of the angle alone, falling with the angle's distance to q's around
// the axis. Sphere: radius^2 + |d|^2 - 2 radius (z cos u + rho sin u cos(v - phi)) with
// d = q - center = (rho cos phi, rho sin phi, z); as rho sin u >= 0 the azimuth v nearest to phi
// is best for every polar angle u, and then z cos u + rho c sin u (c = cos(v - phi)) is
// A cos(u - alpha), alpha = atan2(rho c, z) in (-pi, pi], whose maximum over [u0, u1] within
// [0, pi] is alpha when inside, else the better of the two ends.
Eigen::Vector2d ClosedForm(const Patch& patch, const Eigen::Vector3d& q) {
  switch (patch.kind) {
    case PatchKind::kPlane:
      return patch.Clamp(InitialGuess(patch, q));
    case PatchKind::kCylinder: {
      const Eigen::Vector3d d = q - patch.axis_point;
      const double angle = std::atan2(d.dot(patch.e2), d.dot(patch.e1));
      return Eigen::Vector2d(
          NearestAngle(angle, patch.lower[0], patch.upper[0]),
          std::clamp(d.dot(patch.axis_direction), patch.lower[1], patch.upper[1]));
    }
    case PatchKind::kSphere: {
      const Eigen::Vector3d d = q - patch.center;
      if (d.norm() == 0.0) return patch.Clamp(InitialGuess(patch, q));
      const double rho = std::hypot(d.x(), d.y());
      const double phi = std::atan2(d.y(), d.x());
      const double v = NearestAngle(phi, patch.lower[1], patch.upper[1]);
      const double alpha = std::atan2(rho * std::cos(v - phi), d.z());
      double u = alpha;
      if (!(alpha >= patch.lower[0] && alpha <= patch.upper[0])) {
        u = std::cos(patch.lower[0] - alpha) >= std::cos(patch.upper[0] - alpha) ? patch.lower[0]
                                                                                 : patch.upper[0];
      }
      return Eigen::Vector2d(u, v);
    }
    case PatchKind::kBezier:
      break;
  }
  return patch.Clamp(InitialGuess(patch, q));
}

}  // namespace

Projection ProjectToPatch(const Patch& patch, const Eigen::Vector3d& q) {
  if (patch.kind == PatchKind::kBezier) return ProjectToPatchWithCeres(patch, q);
  Projection out;
  out.uv = patch.Clamp(ClosedForm(patch, q));
  out.p = patch.Point(out.uv);
  out.distance = (out.p - q).norm();
  return out;
}

Projection ProjectToPatchWithCeres(const Patch& patch, const Eigen::Vector3d& q) {
  Projection out;
  double uv[2];
  const Eigen::Vector2d guess = patch.Clamp(InitialGuess(patch, q));
  uv[0] = guess[0];
  uv[1] = guess[1];

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<PointResidual, 3, 2>(new PointResidual(patch, q)), nullptr,
      uv);
  for (int k = 0; k < 2; ++k) {
    if (std::isfinite(patch.lower[k])) problem.SetParameterLowerBound(uv, k, patch.lower[k]);
    if (std::isfinite(patch.upper[k])) problem.SetParameterUpperBound(uv, k, patch.upper[k]);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-20;
  options.parameter_tolerance = 1e-15;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size());
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  if (!out.converged) out.message = summary.message;

  Eigen::Vector2d result(uv[0], uv[1]);
  if (!result.allFinite()) result = guess;
  // Ceres keeps the box; a plane's polygon is clamped afterwards (the nearest point of the
  // polygon is the nearest point of the patch, as the plane's parameters are isometric).
  out.uv = patch.Clamp(result);
  out.p = patch.Point(out.uv);
  out.distance = (out.p - q).norm();
  return out;
}

}  // namespace trigrasp::smooth
