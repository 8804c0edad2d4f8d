#pragma once

// Normals that vary smoothly across a mesh's smooth edges and keep its sharp ones: per corner of a
// face, the area-weighted mean normal of the faces around the corner's vertex whose normals are
// within a given angle of the face's own; inside a face, their barycentric blend. The polish's
// first ascent (PolishOptions::smooth_steps) moves contacts with them. A shared internal of the
// library (src/trigrasp/internal/): the mesh module offers it to the planner and implements it
// (mesh/internal/corner_normals.cpp); no input checks.

#include <Eigen/Core>
#include <unordered_map>

#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp::internal {

class CornerNormals {
 public:
  // cos_sharp: a face around the vertex counts when its normal's cosine with the face's own is at
  // least this (cos 30 degrees: the polish's sharp edges).
  CornerNormals(const TriangleMesh& mesh, double cos_sharp) : mesh_(mesh), cos_sharp_(cos_sharp) {}

  // The normal at corner k (0, 1, 2) of face f. Found by walking the vertex's fan through the
  // mesh's neighbours (both ways on a boundary), so only the corners asked for cost anything;
  // each is kept once found.
  const Eigen::Vector3d& AtCorner(int f, int k);
  // The unit blend of p's face's corner normals by p's barycentric coordinates.
  Eigen::Vector3d At(const SurfacePoint& p);

 private:
  const TriangleMesh& mesh_;
  const double cos_sharp_;
  std::unordered_map<long long, Eigen::Vector3d> found_;  // by 3 f + k
};

}  // namespace trigrasp::internal
