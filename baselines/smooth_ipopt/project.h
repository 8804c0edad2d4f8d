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
  int iterations = 0;                            // Ceres iterations
  bool converged = true;                         // Ceres reported convergence
  std::string message;                           // Ceres' message when it did not
};

// Minimises |P(u, v) - q|^2 over the patch's parameter box with Ceres (automatic derivatives,
// trust region with the box as bounds), from a closed-form initial guess (exact for a plane,
// sphere and cylinder, the nearest of a grid of parameters for a Bezier patch); a plane's result
// is then clamped into its polygon. Never throws for a finite q.
Projection ProjectToPatch(const Patch& patch, const Eigen::Vector3d& q);

}  // namespace trigrasp::smooth
