#pragma once

// A fingertip with a size (PlannerOptions::fingertip_radius): a contact is admissible only where
// a sphere of that radius touching the surface there, on its outside along the outward normal,
// cuts no other part of the mesh. Internal to the planner; docs/design.md, "Grasp rules".

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "trigrasp/format_number.h"
#include "trigrasp/mesh/closest_point.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/internal/grasp_rules.h"

namespace trigrasp::internal {

// The mesh's AABB tree (ClosestPoints, built once), asked how far a fingertip's centre is from
// the surface. Immutable after construction; any threads may use it at once. `mesh` must outlive
// it.
class FingertipReach {
 public:
  // `radius` > 0, in the mesh's units.
  FingertipReach(const TriangleMesh& mesh, double radius);

  // Whether the sphere of the radius centred at p + radius n (n the outward unit normal at p)
  // keeps clear of the mesh: no point of the mesh nearer its centre than the radius, less a
  // relative 1e-9 for the rounding of the point at p itself. False on the inside of a corner
  // or a groove narrower than the sphere, and where another part of the object is within it.
  bool Reaches(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const;

  double radius() const { return radius_; }

 private:
  ClosestPoints nearest_;
  double radius_;
};

// Another grasp's rules (free or a reach) and every contact reachable by the fingertip. A draw
// is the other rules' draw, taken when every contact of it is reachable, else drawn again, up to
// kAttempts times (then no grasp: the planner reports no admissible grasp).
class FingertipRules final : public GraspRules<SurfacePoint> {
 public:
  static constexpr int kAttempts = 1000;

  // `inner`, `surface` and `reach` must outlive the rules.
  FingertipRules(const GraspRules<SurfacePoint>& inner, const GraspSurface& surface,
                 const FingertipReach& reach)
      : inner_(inner), surface_(surface), reach_(reach) {}

  bool Draw(const GraspSurface& surface, int fingers, Rng& rng,
            std::vector<SurfacePoint>* grasp) const override {
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      if (!inner_.Draw(surface, fingers, rng, grasp)) return false;
      if (AllReached(*grasp)) return true;
    }
    grasp->clear();
    return false;
  }

  bool draws_admitted() const override { return inner_.draws_admitted(); }

  bool Admits(const std::vector<SurfacePoint>& grasp, int finger,
              const SurfacePoint& candidate) const override {
    return Reached(candidate) && inner_.Admits(grasp, finger, candidate);
  }

  bool AdmitsGrasp(const std::vector<SurfacePoint>& grasp) const override {
    return AllReached(grasp) && inner_.AdmitsGrasp(grasp);
  }

  std::string Describe() const override {
    const std::string each =
        "every contact reachable by a fingertip of radius " + FormatShortest(reach_.radius());
    return inner_.free() ? each : inner_.Describe() + "; " + each;
  }

 private:
  bool Reached(const SurfacePoint& s) const {
    const Contact c = surface_.ContactAt(s);
    return reach_.Reaches(c.p, c.n_out);
  }
  bool AllReached(const std::vector<SurfacePoint>& grasp) const {
    for (const SurfacePoint& s : grasp) {
      if (!Reached(s)) return false;
    }
    return true;
  }

  const GraspRules<SurfacePoint>& inner_;
  const GraspSurface& surface_;
  const FingertipReach& reach_;
};

}  // namespace trigrasp::internal
