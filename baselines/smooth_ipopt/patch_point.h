#pragma once

#include <cmath>

#include "smooth_ipopt/patch.h"

namespace trigrasp::smooth {

// P(u, v) of a patch for any scalar type T (double, or an automatic-differentiation type), the
// one formula behind Patch::Point and the projection's residual. Conventions: see Patch.
template <typename T>
void PatchPoint(const Patch& patch, const T* uv, T* p) {
  using std::cos;
  using std::sin;
  switch (patch.kind) {
    case PatchKind::kPlane:
      for (int k = 0; k < 3; ++k) p[k] = patch.point[k] + uv[0] * patch.t1[k] + uv[1] * patch.t2[k];
      return;
    case PatchKind::kCylinder: {
      const T c = cos(uv[0]), s = sin(uv[0]);
      for (int k = 0; k < 3; ++k) {
        p[k] = patch.axis_point[k] + uv[1] * patch.axis_direction[k] +
               patch.radius * (c * patch.e1[k] + s * patch.e2[k]);
      }
      return;
    }
    case PatchKind::kSphere: {
      const T st = sin(uv[0]);
      p[0] = patch.center[0] + patch.radius * st * cos(uv[1]);
      p[1] = patch.center[1] + patch.radius * st * sin(uv[1]);
      p[2] = patch.center[2] + patch.radius * cos(uv[0]);
      return;
    }
    case PatchKind::kBezier: {
      const T one = T(1.0);
      const T a = one - uv[0], b = one - uv[1];
      const T bu[4] = {a * a * a, 3.0 * a * a * uv[0], 3.0 * a * uv[0] * uv[0],
                       uv[0] * uv[0] * uv[0]};
      const T bv[4] = {b * b * b, 3.0 * b * b * uv[1], 3.0 * b * uv[1] * uv[1],
                       uv[1] * uv[1] * uv[1]};
      for (int k = 0; k < 3; ++k) p[k] = T(0.0);
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
          const T w = bu[i] * bv[j];
          for (int k = 0; k < 3; ++k) p[k] += w * patch.control_points[4 * i + j][k];
        }
      }
      return;
    }
  }
}

}  // namespace trigrasp::smooth
