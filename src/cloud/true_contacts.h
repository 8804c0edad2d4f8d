#pragma once

#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp::cloud {

// Each contact moved to the nearest mesh point (ClosestPoint), with that face's outward normal:
// the grasp the planner chose on the cloud, as it lands on the true surface.
std::vector<Contact> TrueContacts(const TriangleMesh& mesh, const std::vector<Contact>& contacts);

}  // namespace trigrasp::cloud
