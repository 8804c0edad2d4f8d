#include "trigrasp/mesh/sample_surface.h"
#include "trigrasp/planner/grasp_surface.h"

namespace trigrasp {

SurfacePoint MeshSurface::RandomLocation(Rng& rng) const { return SampleSurfacePoint(mesh_, rng); }

void MeshSurface::Candidates(const SurfacePoint& from, double step, Rng& rng,
                             std::vector<SurfacePoint>* out) const {
  // Eqs. 5-10: the six moves in the face's (alpha1, alpha2), in the paper's order.
  const double moves[6][2] = {{step, 0.0},  {-step, 0.0},  {0.0, step},
                              {0.0, -step}, {step, -step}, {-step, step}};
  out->clear();
  for (const auto& move : moves) {
    const FaceStep s = StepInFace(mesh_, from, move[0], move[1], rng);
    switch (s.kind) {
      case FaceStep::Kind::kInside:
        out->push_back(s.point);
        break;
      case FaceStep::Kind::kCrossed:
        // The paper replaces a candidate outside the triangle by a random point of the
        // neighbour across the edge its segment crosses (Sec. IV, Fig. 3).
        out->push_back(SamplePointInFace(mesh_, s.next_face, rng));
        break;
      case FaceStep::Kind::kBoundary:
        break;  // nothing to walk onto across a boundary edge of an open mesh
    }
  }
}

Contact MeshSurface::ContactAt(const SurfacePoint& location) const {
  return trigrasp::ContactAt(mesh_, location);
}

}  // namespace trigrasp
