#pragma once

#include <Eigen/Core>
#include <limits>

#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/random.h"

namespace trigrasp {

// A point on a mesh: face f and coordinates (alpha1, alpha2) with
//   p = v1 + alpha1 (v2 - v1) + alpha2 (v3 - v1),  alpha1, alpha2 >= 0,  alpha1 + alpha2 <= 1,
// v1..v3 the face's vertices in stored order (the paper's Eq. 4 with v1 added). Unset fields are
// NaN / kNoFace, never a silent zero.
struct SurfacePoint {
  int face = kNoFace;
  double alpha1 = std::numeric_limits<double>::quiet_NaN();
  double alpha2 = std::numeric_limits<double>::quiet_NaN();

  // Throws InputError when the face is out of range or a coordinate is below -1e-4 or they sum
  // past 1 + 1e-4 (or is not finite).
  void Validate(const TriangleMesh& mesh) const;
  Eigen::Vector3d Position(const TriangleMesh& mesh) const;
};

// The (alpha1, alpha2) of the point of face f nearest to p (clamped to the triangle).
SurfacePoint ProjectToFace(const TriangleMesh& mesh, int face, const Eigen::Vector3d& p);

// The outcome of moving a point by (d_alpha1, d_alpha2) in its face's coordinates.
struct FaceStep {
  enum class Kind {
    kInside,    // the end point is in the same face: `point`
    kCrossed,   // the segment leaves through local edge `edge` into face `next_face`
    kBoundary,  // the segment leaves through local edge `edge`, a boundary edge
  };
  Kind kind = Kind::kInside;
  SurfacePoint point;           // kInside only
  int edge = -1;                // kCrossed and kBoundary
  int next_face = kNoFace;      // kCrossed only
  bool through_vertex = false;  // the segment left exactly through a vertex; `edge` was drawn
};

// Moves `from` by (d_alpha1, d_alpha2). When the segment from the point to the target leaves the
// triangle exactly through a vertex, one of the two edges at that vertex is chosen with `rng`
// (otherwise rng is not used).
FaceStep StepInFace(const TriangleMesh& mesh, const SurfacePoint& from, double d_alpha1,
                    double d_alpha2, Rng& rng);

}  // namespace trigrasp
