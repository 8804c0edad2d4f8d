#include "trigrasp/mesh/surface_point.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>

#include "trigrasp/error.h"

namespace trigrasp {
namespace {

// How far outside the triangle a stored coordinate may be (rounding in a walk), as in
// geometry-central's SurfacePoint::validate.
constexpr double kCoordinateTolerance = 1e-4;

// Two exit parameters closer than this mean the segment leaves through the vertex the two edges
// share.
constexpr double kVertexTie = 1e-12;

std::string Num(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

}  // namespace

void SurfacePoint::Validate(const TriangleMesh& mesh) const {
  if (face < 0 || face >= mesh.num_faces())
    throw InputError("surface point: face " + std::to_string(face) + " out of range (" +
                     std::to_string(mesh.num_faces()) + " faces)");
  // Built only for a message: this check runs for every contact the planner evaluates.
  const auto where = [&] { return "surface point on face " + std::to_string(face) + ": "; };
  if (!std::isfinite(alpha1) || !std::isfinite(alpha2))
    throw InputError(where() + "non-finite coordinates (" + Num(alpha1) + ", " + Num(alpha2) + ")");
  if (alpha1 < -kCoordinateTolerance)
    throw InputError(where() + "alpha1 = " + Num(alpha1) + " is below -1e-4");
  if (alpha2 < -kCoordinateTolerance)
    throw InputError(where() + "alpha2 = " + Num(alpha2) + " is below -1e-4");
  if (alpha1 + alpha2 > 1.0 + kCoordinateTolerance)
    throw InputError(where() + "alpha1 + alpha2 = " + Num(alpha1 + alpha2) + " exceeds 1 + 1e-4");
}

Eigen::Vector3d SurfacePoint::Position(const TriangleMesh& mesh) const {
  const auto& V = mesh.vertices();
  const auto& F = mesh.faces();
  const Eigen::Vector3d v1 = V.row(F(face, 0)), v2 = V.row(F(face, 1)), v3 = V.row(F(face, 2));
  return v1 + alpha1 * (v2 - v1) + alpha2 * (v3 - v1);
}

SurfacePoint ProjectToFace(const TriangleMesh& mesh, int face, const Eigen::Vector3d& p) {
  if (face < 0 || face >= mesh.num_faces())
    throw InputError("ProjectToFace: face " + std::to_string(face) + " out of range (" +
                     std::to_string(mesh.num_faces()) + " faces)");
  const auto& V = mesh.vertices();
  const auto& F = mesh.faces();
  const Eigen::Vector3d a = V.row(F(face, 0)), b = V.row(F(face, 1)), c = V.row(F(face, 2));
  // Closest point on a triangle by Voronoi regions (Ericson, Real-Time Collision Detection 5.1.5);
  // its (v, w) are exactly (alpha1, alpha2).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  SurfacePoint out;
  out.face = face;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) {
    out.alpha1 = 0.0, out.alpha2 = 0.0;
    return out;
  }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) {
    out.alpha1 = 1.0, out.alpha2 = 0.0;
    return out;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    out.alpha1 = d1 / (d1 - d3), out.alpha2 = 0.0;
    return out;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) {
    out.alpha1 = 0.0, out.alpha2 = 1.0;
    return out;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    out.alpha1 = 0.0, out.alpha2 = d2 / (d2 - d6);
    return out;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    out.alpha1 = 1.0 - w, out.alpha2 = w;
    return out;
  }
  const double denom = 1.0 / (va + vb + vc);
  out.alpha1 = vb * denom;
  out.alpha2 = vc * denom;
  return out;
}

FaceStep StepInFace(const TriangleMesh& mesh, const SurfacePoint& from, double d_alpha1,
                    double d_alpha2, Rng& rng) {
  from.Validate(mesh);
  if (!std::isfinite(d_alpha1) || !std::isfinite(d_alpha2))
    throw InputError("StepInFace: non-finite displacement (" + Num(d_alpha1) + ", " +
                     Num(d_alpha2) + ")");
  const double t1 = from.alpha1 + d_alpha1, t2 = from.alpha2 + d_alpha2;
  FaceStep step;
  // Constraint values g_e(t) = g0 + t dg along the segment; edge e is where g_e = 0.
  const std::array<double, 3> g0 = {from.alpha2, 1.0 - from.alpha1 - from.alpha2, from.alpha1};
  const std::array<double, 3> g1 = {t2, 1.0 - t1 - t2, t1};
  if (g1[0] >= 0.0 && g1[1] >= 0.0 && g1[2] >= 0.0) {
    step.kind = FaceStep::Kind::kInside;
    step.point.face = from.face;
    step.point.alpha1 = t1;
    step.point.alpha2 = t2;
    return step;
  }
  // Exit parameter of each violated constraint. A start slightly outside (within the validation
  // tolerance) exits at t = 0.
  std::array<double, 3> t_exit;
  for (int e = 0; e < 3; ++e) {
    if (g1[e] >= 0.0) {
      t_exit[e] = std::numeric_limits<double>::infinity();
    } else {
      const double dg = g1[e] - g0[e];  // < 0, since g1 < 0 <= g0 or g0 < 0 too
      t_exit[e] = g0[e] <= 0.0 ? 0.0 : std::clamp(-g0[e] / dg, 0.0, 1.0);
    }
  }
  int best = 0;
  for (int e = 1; e < 3; ++e)
    if (t_exit[e] < t_exit[best]) best = e;
  std::array<int, 3> tied;
  int num_tied = 0;
  for (int e = 0; e < 3; ++e)
    if (std::isfinite(t_exit[e]) && t_exit[e] - t_exit[best] <= kVertexTie) tied[num_tied++] = e;
  int edge = best;
  if (num_tied >= 2) {
    // Exactly through a vertex (two edges; three only for a zero-length step at a vertex of a
    // tie-breaking ambiguity, where the first two are as good as any).
    edge = tied[UniformInt(rng, 2)];
    step.through_vertex = true;
  }
  step.edge = edge;
  const int next = mesh.neighbours()(from.face, edge);
  if (next == kNoFace) {
    step.kind = FaceStep::Kind::kBoundary;
  } else {
    step.kind = FaceStep::Kind::kCrossed;
    step.next_face = next;
  }
  return step;
}

}  // namespace trigrasp
