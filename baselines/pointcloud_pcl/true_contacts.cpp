#include "pointcloud_pcl/true_contacts.h"

#include <limits>

namespace trigrasp::cloud {

// A brute force over the faces: it runs once per contact of a finished plan, and the meshes of
// the paper have thousands of faces, so an acceleration structure would not pay for itself.
SurfacePoint NearestSurfacePoint(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  SurfacePoint best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const SurfacePoint s = ProjectToFace(mesh, f, p);
    const double d2 = (s.Position(mesh) - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = s;
    }
  }
  return best;
}

std::vector<Contact> TrueContacts(const TriangleMesh& mesh, const std::vector<Contact>& contacts) {
  std::vector<Contact> out;
  out.reserve(contacts.size());
  for (const Contact& c : contacts) out.push_back(ContactAt(mesh, NearestSurfacePoint(mesh, c.p)));
  return out;
}

}  // namespace trigrasp::cloud
