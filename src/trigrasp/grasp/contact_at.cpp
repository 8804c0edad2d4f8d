#include "trigrasp/grasp/contact_wrenches.h"

namespace trigrasp {

// Kept apart from contact_wrenches.cpp so that users of ContactWrenches alone do not pull in
// the SurfacePoint implementation.
Contact ContactAt(const TriangleMesh& mesh, const SurfacePoint& point) {
  point.Validate(mesh);
  Contact contact;
  contact.p = point.Position(mesh);
  contact.n_out = mesh.face_normals().row(point.face).transpose();
  return contact;
}

}  // namespace trigrasp
