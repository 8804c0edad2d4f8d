#pragma once

// Meshes with known geometry for the tests and benchmarks.

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp {
namespace testing_meshes {

// The cube [-1, 1]^3 as 12 outward-oriented triangles.
inline TriangleMesh Cube() {
  Eigen::MatrixX3d V(8, 3);
  V << -1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1, -1, -1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1;
  Eigen::MatrixX3i F(12, 3);
  F << 0, 2, 1, 0, 3, 2,  // z = -1
      4, 5, 6, 4, 6, 7,   // z = +1
      0, 1, 5, 0, 5, 4,   // y = -1
      2, 3, 7, 2, 7, 6,   // y = +1
      1, 2, 6, 1, 6, 5,   // x = +1
      0, 4, 7, 0, 7, 3;   // x = -1
  return TriangleMesh(V, F);
}

// A UV sphere of radius 1 with polar triangle fans: 2 * segments * (rings - 1) triangles.
inline TriangleMesh UvSphere(int segments, int rings) {
  const int n = segments * (rings - 1) + 2;
  Eigen::MatrixX3d V(n, 3);
  V.row(0) << 0, 0, 1;
  for (int r = 1; r < rings; ++r) {
    const double theta = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      V.row(1 + (r - 1) * segments + s) << std::sin(theta) * std::cos(phi),
          std::sin(theta) * std::sin(phi), std::cos(theta);
    }
  }
  V.row(n - 1) << 0, 0, -1;
  Eigen::MatrixX3i F(2 * segments * (rings - 1), 3);
  int k = 0;
  auto ring = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) F.row(k++) << 0, ring(1, s), ring(1, s + 1);
  for (int r = 1; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      F.row(k++) << ring(r, s), ring(r + 1, s), ring(r + 1, s + 1);
      F.row(k++) << ring(r, s), ring(r + 1, s + 1), ring(r, s + 1);
    }
  }
  for (int s = 0; s < segments; ++s)
    F.row(k++) << n - 1, ring(rings - 1, s + 1), ring(rings - 1, s);
  return TriangleMesh(V, F);
}

}  // namespace testing_meshes
}  // namespace trigrasp
