#include "trigrasp/mesh/sample_surface.h"

#include <algorithm>
#include <string>

#include "trigrasp/error.h"

namespace trigrasp {

SurfacePoint SamplePointInFace(const TriangleMesh& mesh, int face, Rng& rng) {
  if (face < 0 || face >= mesh.num_faces())
    throw InputError("SamplePointInFace: face " + std::to_string(face) + " out of range (" +
                     std::to_string(mesh.num_faces()) + " faces)");
  // A uniform point of the unit square, folded onto the triangle alpha1 + alpha2 <= 1: the fold
  // maps the upper half onto the lower one with unit Jacobian, so the density stays uniform.
  double r1 = Uniform01(rng);
  double r2 = Uniform01(rng);
  if (r1 + r2 > 1.0) {
    r1 = 1.0 - r1;
    r2 = 1.0 - r2;
  }
  SurfacePoint p;
  p.face = face;
  p.alpha1 = r1;
  p.alpha2 = r2;
  return p;
}

SurfacePoint SampleSurfacePoint(const TriangleMesh& mesh, Rng& rng) {
  const Eigen::VectorXd& cdf = mesh.area_cdf();
  const double u = Uniform01(rng);  // in [0, 1); the last CDF entry is exactly 1
  const double* begin = cdf.data();
  const double* end = begin + cdf.size();
  const int face = static_cast<int>(
      std::min<std::ptrdiff_t>(std::upper_bound(begin, end, u) - begin, cdf.size() - 1));
  return SamplePointInFace(mesh, face, rng);
}

}  // namespace trigrasp
