#include "trigrasp/mesh/sample_surface.h"

#include <algorithm>
#include <string>
#include <vector>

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

int FaceOfDraw(const TriangleMesh& mesh, double u) {
  // The guide table starts the search at most a few faces before the answer, so a draw costs
  // O(1) cache misses instead of a binary search's log #F on a large mesh; the face is the same.
  const Eigen::VectorXd& cdf = mesh.area_cdf();
  const std::vector<int>& guide = mesh.area_guide();
  const int nf = mesh.num_faces();
  const int k = std::min(std::max(static_cast<int>(u * nf), 0), nf - 1);
  int face = guide[k];
  if (face > 0 && cdf(face - 1) > u) {
    // u * nf rounded up into the next bucket: fall back to the binary search.
    const double* begin = cdf.data();
    face = static_cast<int>(std::upper_bound(begin, begin + nf, u) - begin);
  }
  while (face < nf - 1 && cdf(face) <= u) ++face;
  return face;
}

SurfacePoint SampleSurfacePoint(const TriangleMesh& mesh, Rng& rng) {
  const double u = Uniform01(rng);  // in [0, 1); the last CDF entry is exactly 1
  return SamplePointInFace(mesh, FaceOfDraw(mesh, u), rng);
}

}  // namespace trigrasp
