#pragma once

#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/random.h"

namespace trigrasp {

// A point of a point cloud, by its index: where a contact of the point-cloud planner lies. It is
// a location of its own kind, not a face point: it has no face and no barycentric coordinates.
struct CloudPoint {
  int index = -1;
};

// The element a location lies on, as Table IV counts them: a face, or a cloud point.
inline int ElementOf(const SurfacePoint& p) { return p.face; }
inline int ElementOf(const CloudPoint& p) { return p.index; }

// What Algorithm 1 needs from the surface it plans on, for locations of type Location
// (SurfacePoint on a mesh, CloudPoint on a cloud). The triangle walker (MeshSurface) and the
// point-cloud variant implement it; Algorithm 1 and the random sampler are written once, on top.
template <typename Location>
class BasicGraspSurface {
 public:
  virtual ~BasicGraspSurface() = default;

  // Number of elements (triangles or points).
  virtual int num_elements() const = 0;
  // A uniform random location of the surface (area-weighted for a mesh).
  virtual Location RandomLocation(Rng& rng) const = 0;
  // The candidate moves of Algorithm 2 from `from` with step S, appended to `out` (cleared
  // first). A candidate that cannot be used (e.g. it would cross a boundary edge) is left out.
  virtual void Candidates(const Location& from, double step, Rng& rng,
                          std::vector<Location>* out) const = 0;
  // The contact (position, outward normal) at a location.
  virtual Contact ContactAt(const Location& location) const = 0;
  // The triangle mesh the locations lie on, or null (a cloud; a surface that does not say):
  // what PlannerOptions::polish moves the contacts over.
  virtual const TriangleMesh* triangle_mesh() const { return nullptr; }
};

using GraspSurface = BasicGraspSurface<SurfacePoint>;     // a mesh's faces
using CloudGraspSurface = BasicGraspSurface<CloudPoint>;  // a cloud's points

// The triangle walker's surface: Eqs. 5-10 in the face's (alpha1, alpha2); a candidate outside the
// face becomes a uniform random point of the neighbour across the edge the segment leaves through
// (through a vertex: one of the two edges at random); across a boundary edge it is dropped.
class MeshSurface final : public GraspSurface {
 public:
  explicit MeshSurface(const TriangleMesh& mesh) : mesh_(mesh) {}
  int num_elements() const override { return mesh_.num_faces(); }
  SurfacePoint RandomLocation(Rng& rng) const override;
  void Candidates(const SurfacePoint& from, double step, Rng& rng,
                  std::vector<SurfacePoint>* out) const override;
  Contact ContactAt(const SurfacePoint& location) const override;
  const TriangleMesh* triangle_mesh() const override { return &mesh_; }
  const TriangleMesh& mesh() const { return mesh_; }

 private:
  const TriangleMesh& mesh_;
};

}  // namespace trigrasp
