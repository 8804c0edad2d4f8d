#include "trigrasp/mesh/closest_point.h"

#include <limits>
#include <vector>

namespace trigrasp {
namespace {

// A brute force over the faces: the callers ask once per contact of a finished plan, or once per
// point when a cloud is compared with its mesh, which on the paper's meshes (thousands of faces)
// takes milliseconds to a second; a search structure would have to be built and kept per mesh by
// the caller, and no caller needs that yet.
template <typename Wanted>
SurfacePoint Nearest(const TriangleMesh& mesh, const Eigen::Vector3d& p, Wanted wanted) {
  SurfacePoint best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (!wanted(f)) continue;
    const SurfacePoint s = ProjectToFace(mesh, f, p);
    const double d2 = (s.Position(mesh) - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = s;
    }
  }
  return best;
}

}  // namespace

SurfacePoint ClosestPoint(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  return Nearest(mesh, p, [](int) { return true; });
}

SurfacePoint ClosestPointOnPatch(const TriangleMesh& mesh, int patch, const Eigen::Vector3d& p) {
  const std::vector<int>& ids = mesh.patch_ids();
  return Nearest(mesh, p, [&](int f) { return ids.empty() || ids[f] == patch; });
}

}  // namespace trigrasp
