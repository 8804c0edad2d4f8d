#include "trigrasp/mesh/trace.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "trigrasp/check.h"
#include "trigrasp/error.h"

namespace trigrasp {

namespace {

// A walk crosses at most this many edges (a safeguard against a cycle on a degenerate mesh).
constexpr int kMaxCrossings = 100000;
// A walk that crosses this many edges in a row without advancing is circling a vertex
// (rounding in a fan of faces) and stops there.
constexpr int kMaxStalledCrossings = 64;

}  // namespace

TraceResult TraceOnMesh(const TriangleMesh& mesh, const SurfacePoint& from,
                        const Eigen::Vector3d& direction, double length, bool within_face) {
  from.Validate(mesh);
  if (!direction.allFinite() || !std::isfinite(length) || length < 0.0) {
    throw InputError("TraceOnMesh: the direction must be finite and the length >= 0, got |d| " +
                     std::to_string(direction.norm()) + ", length " + std::to_string(length));
  }
  const auto& V = mesh.vertices();
  const auto& F = mesh.faces();
  const auto& N = mesh.face_normals();
  TraceResult out;
  out.end = from;
  int face = from.face;
  double a1 = std::clamp(from.alpha1, 0.0, 1.0), a2 = std::clamp(from.alpha2, 0.0, 1.0 - a1);
  Eigen::Vector3d n = N.row(face);
  Eigen::Vector3d t = direction - direction.dot(n) * n;
  double remaining = length;
  if (t.norm() == 0.0 || remaining == 0.0) return out;
  t.normalize();
  bool sliding = false;
  int slide_edge = -1;
  int stalled = 0;  // edges crossed in a row without advancing
  for (;;) {
    const Eigen::Vector3d v0 = V.row(F(face, 0)), v1 = V.row(F(face, 1)), v2 = V.row(F(face, 2));
    const Eigen::Vector3d e1 = v1 - v0, e2 = v2 - v0;
    // (d_alpha1, d_alpha2) per unit length along t: [e1 e2] d = t in the face's plane.
    Eigen::Matrix2d G;
    G << e1.dot(e1), e1.dot(e2), e1.dot(e2), e2.dot(e2);
    const Eigen::Vector2d d = G.ldlt().solve(Eigen::Vector2d(e1.dot(t), e2.dot(t)));
    // The distance to each edge the direction leaves through: edge 0 (alpha2 = 0), edge 1
    // (alpha1 + alpha2 = 1), edge 2 (alpha1 = 0).
    double hit = std::numeric_limits<double>::infinity();
    int edge = -1;
    const double rate[3] = {-d(1), d(0) + d(1), -d(0)};
    const double room[3] = {a2, 1.0 - a1 - a2, a1};
    // A rate this small against the others is a direction along the edge (zero up to
    // rounding): the walk does not leave through it. Taken as leaving, a walk along a crease
    // through a vertex would cross back and forth between the crease's two faces forever.
    const double along_edge = 1e-12 * std::max({std::abs(d(0)), std::abs(d(1)), 1e-300});
    for (int e = 0; e < 3; ++e) {
      if (e == slide_edge || rate[e] <= along_edge) continue;
      const double s = std::max(room[e], 0.0) / rate[e];
      if (s < hit) hit = s, edge = e;
    }
    if (edge < 0 || hit >= remaining) {
      a1 += remaining * d(0), a2 += remaining * d(1);
      out.travelled += remaining;
      break;
    }
    a1 += hit * d(0), a2 += hit * d(1);
    if (edge == 0) a2 = 0.0;
    if (edge == 2) a1 = 0.0;
    if (edge == 1) a2 = 1.0 - a1;
    a1 = std::clamp(a1, 0.0, 1.0), a2 = std::clamp(a2, 0.0, 1.0 - a1);
    out.travelled += hit;
    remaining -= hit;
    if (out.first_edge < 0 && face == from.face && !sliding) out.first_edge = edge;
    if (within_face) {
      // Slide along the edge met (once: its end is a vertex, where the walk stops).
      if (sliding) break;
      const Eigen::Vector3d pa = V.row(F(face, edge)), pb = V.row(F(face, (edge + 1) % 3));
      const Eigen::Vector3d axis = (pb - pa).normalized();
      const double along = t.dot(axis);
      if (along == 0.0) break;
      remaining *= std::abs(along);
      t = along > 0.0 ? axis : Eigen::Vector3d(-axis);
      sliding = true;
      slide_edge = edge;
      continue;
    }
    const int next = mesh.neighbours()(face, edge);
    if (next == kNoFace) {
      out.stopped_at_boundary = true;
      break;
    }
    if (++out.crossings > kMaxCrossings) break;
    stalled = hit > 0.0 ? 0 : stalled + 1;
    if (stalled > kMaxStalledCrossings) break;
    // Unfold: the component along the edge stays, the one across it turns into the next face.
    const Eigen::Vector3d p = v0 + a1 * e1 + a2 * e2;
    const Eigen::Vector3d pa = V.row(F(face, edge)), pb = V.row(F(face, (edge + 1) % 3));
    const Eigen::Vector3d axis = (pb - pa).normalized();
    const double along = t.dot(axis);
    const double across = std::sqrt(std::max(0.0, 1.0 - along * along));
    const Eigen::Vector3d n_next = N.row(next);
    Eigen::Vector3d into = n_next.cross(axis).normalized();
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) centroid += V.row(F(next, k)).transpose() / 3.0;
    if (into.dot(centroid - p) < 0.0) into = -into;
    t = (along * axis + across * into).normalized();
    face = next;
    const SurfacePoint q = ProjectToFace(mesh, face, p);
    a1 = q.alpha1, a2 = q.alpha2;
  }
  out.end.face = face;
  out.end.alpha1 = std::clamp(a1, 0.0, 1.0);
  out.end.alpha2 = std::clamp(a2, 0.0, 1.0 - out.end.alpha1);
  return out;
}

}  // namespace trigrasp
