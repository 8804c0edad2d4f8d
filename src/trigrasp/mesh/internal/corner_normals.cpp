#include "trigrasp/internal/corner_normals.h"

#include "trigrasp/check.h"

namespace trigrasp::internal {

const Eigen::Vector3d& CornerNormals::AtCorner(int f, int k) {
  const long long key = 3LL * f + k;
  if (const auto it = found_.find(key); it != found_.end()) return it->second;
  const auto& F = mesh_.faces();
  const auto& N = mesh_.face_normals();
  const auto& A = mesh_.face_areas();
  const auto& adjacent = mesh_.neighbours();
  const int v = F(f, k);
  const Eigen::Vector3d own = N.row(f);
  Eigen::Vector3d sum = A(f) * own;
  // The local corner of v in face g.
  const auto corner = [&](int g) {
    for (int c = 0; c < 3; ++c) {
      if (F(g, c) == v) return c;
    }
    TRIGRASP_CHECK(false, "a face of a vertex's fan does not hold the vertex");
    return -1;
  };
  // Local edge e joins local corners e and e + 1: corner c is on edges c and c + 2 (mod 3). From
  // f across `first`, then on across the other edge at v of each face met, until the walk is back
  // at f or leaves the mesh (then it goes the other way from f, across `second`).
  bool closed = false;
  for (const int first : {k, (k + 2) % 3}) {
    if (closed) break;
    int from = f, edge = first;
    for (int steps = 0;; ++steps) {
      TRIGRASP_CHECK(steps <= static_cast<int>(F.rows()), "a vertex's fan does not end");
      const int g = adjacent(from, edge);
      if (g == kNoFace) break;
      if (g == f) {
        closed = true;
        break;
      }
      const Eigen::Vector3d n = N.row(g);
      if (n.dot(own) >= cos_sharp_) sum += A(g) * n;
      // The edge of g at v that is not the one back to `from`.
      const int c = corner(g);
      edge = adjacent(g, c) == from ? (c + 2) % 3 : c;
      from = g;
    }
  }
  const double length = sum.norm();
  return found_.emplace(key, length > 0.0 ? Eigen::Vector3d(sum / length) : own).first->second;
}

Eigen::Vector3d CornerNormals::At(const SurfacePoint& p) {
  const Eigen::Vector3d n = (1.0 - p.alpha1 - p.alpha2) * AtCorner(p.face, 0) +
                            p.alpha1 * AtCorner(p.face, 1) + p.alpha2 * AtCorner(p.face, 2);
  const double length = n.norm();
  return length > 0.0 ? Eigen::Vector3d(n / length)
                      : Eigen::Vector3d(mesh_.face_normals().row(p.face));
}

}  // namespace trigrasp::internal
