#pragma once

#include <Eigen/Core>
#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp::cloud {

// The point of the mesh nearest to p (ProjectToFace on every face; ties to the lowest face).
SurfacePoint NearestSurfacePoint(const TriangleMesh& mesh, const Eigen::Vector3d& p);

// Each contact moved to the nearest mesh point, with that face's outward normal: the grasp the
// planner chose on the cloud, as it lands on the true surface.
std::vector<Contact> TrueContacts(const TriangleMesh& mesh, const std::vector<Contact>& contacts);

}  // namespace trigrasp::cloud
