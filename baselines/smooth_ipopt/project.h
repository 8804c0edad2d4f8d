#pragma once

#include <Eigen/Core>
#include <string>

#include "smooth_ipopt/patch.h"

namespace trigrasp::smooth {

// The closest point of a patch to a point q.
struct Projection {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // in the patch's domain
  Eigen::Vector3d p = Eigen::Vector3d::Zero();   // P(uv)
  double distance = 0.0;                         // |P(uv) - q|
  int iterations = 0;                            // Ceres iterations (0 for a closed form)
  bool converged = true;                         // Ceres reported convergence (a closed form: true)
  std::string message;                           // Ceres' message when it did not
};

// The point of the patch's parameter box nearest to q (then clamped into a plane's polygon):
// in closed form for a plane, a cylinder and a sphere, whose distance separates into one
// parameter at a time; with Ceres (ProjectToPatchWithCeres) for a Bezier patch. Never throws for
// a finite q.
Projection ProjectToPatch(const Patch& patch, const Eigen::Vector3d& q);

// Minimises |P(u, v) - q|^2 over the patch's parameter box with Ceres (automatic derivatives,
// trust region with the box as bounds), from a closed-form initial guess (exact for a plane,
// sphere and cylinder whose q's angles are in range, the nearest of a grid of parameters for a
// Bezier patch); a plane's result is then clamped into its polygon. ProjectToPatch's method for
// Bezier patches, and for the others the independent check of its closed forms. Never throws for
// a finite q.
Projection ProjectToPatchWithCeres(const Patch& patch, const Eigen::Vector3d& q);

}  // namespace trigrasp::smooth
