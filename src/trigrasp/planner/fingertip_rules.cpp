// The fingertip's reach (internal/fingertip_rules.h): the distance from a fingertip's centre to
// the mesh, from the mesh's AABB tree (ClosestPoints).
#include "trigrasp/planner/internal/fingertip_rules.h"

#include <cmath>

#include "trigrasp/check.h"

namespace trigrasp::internal {

FingertipReach::FingertipReach(const TriangleMesh& mesh, double radius)
    : nearest_(mesh), radius_(radius) {
  TRIGRASP_CHECK(radius > 0.0 && std::isfinite(radius), "a fingertip radius that is not > 0");
}

bool FingertipReach::Reaches(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const {
  return nearest_.Distance(p + radius_ * n) >= radius_ * (1.0 - 1e-9);
}

}  // namespace trigrasp::internal
