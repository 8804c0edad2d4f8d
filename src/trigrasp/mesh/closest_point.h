#pragma once

#include <Eigen/Core>
#include <memory>

#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp {

// The point of `mesh` nearest to p (a 3-vector): the nearest of the faces' closest points
// (ProjectToFace), ties going to the lowest face. Returns face kNoFace for a mesh without faces.
SurfacePoint ClosestPoint(const TriangleMesh& mesh, const Eigen::Vector3d& p);

// The same over the faces of one patch (mesh.patch_ids()[f] == patch); a mesh without patch ids
// is one patch that holds every face, whatever its id. Returns face kNoFace when the patch has no
// faces.
SurfacePoint ClosestPointOnPatch(const TriangleMesh& mesh, int patch, const Eigen::Vector3d& p);

// ClosestPoint's answers, to the bit (the same face on a tie), from an AABB tree of the faces
// built once: for callers that ask many times of one mesh (the robust scores' perturbed contacts).
// Immutable after construction; any threads may use it at once. `mesh` must outlive it.
class ClosestPoints {
 public:
  explicit ClosestPoints(const TriangleMesh& mesh);
  ~ClosestPoints();
  ClosestPoints(const ClosestPoints&) = delete;
  ClosestPoints& operator=(const ClosestPoints&) = delete;

  SurfacePoint operator()(const Eigen::Vector3d& p) const;

  // The distance from p to the mesh, as the tree measures it (its constructions rounded):
  // infinity for a mesh without faces.
  double Distance(const Eigen::Vector3d& p) const;

 private:
  struct Tree;
  const TriangleMesh& mesh_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace trigrasp
