#pragma once
// Analytic samplers of closed surfaces with their true outward normals, for the point-cloud tests.

#include <Eigen/Core>
#include <cmath>

#include "trigrasp/random.h"

namespace trigrasp::cloud::testing {

struct Samples {
  Eigen::MatrixX3d P;
  Eigen::MatrixX3d N;
  Eigen::VectorXd edge_distance;  // distance to the nearest sharp edge (infinite when none)
};

// Uniform on the sphere of radius r about the origin.
inline Samples SampleSphere(int n, double r, Rng& rng) {
  Samples s{Eigen::MatrixX3d(n, 3), Eigen::MatrixX3d(n, 3), Eigen::VectorXd::Constant(n, INFINITY)};
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d v;
    do {
      const double x = StandardNormal(rng), y = StandardNormal(rng), z = StandardNormal(rng);
      v = Eigen::Vector3d(x, y, z);
    } while (v.norm() < 1e-9);
    v.normalize();
    s.N.row(i) = v.transpose();
    s.P.row(i) = r * v.transpose();
  }
  return s;
}

// Uniform on the surface of the cube [-h, h]^3.
inline Samples SampleCube(int n, double h, Rng& rng) {
  Samples s{Eigen::MatrixX3d(n, 3), Eigen::MatrixX3d(n, 3), Eigen::VectorXd(n)};
  for (int i = 0; i < n; ++i) {
    const int face = UniformInt(rng, 6);
    const int axis = face / 2;
    const double sign = face % 2 == 0 ? 1.0 : -1.0;
    Eigen::Vector3d p, nrm = Eigen::Vector3d::Zero();
    const double a = (2 * Uniform01(rng) - 1) * h, b = (2 * Uniform01(rng) - 1) * h;
    p[axis] = sign * h;
    p[(axis + 1) % 3] = a;
    p[(axis + 2) % 3] = b;
    nrm[axis] = sign;
    s.P.row(i) = p.transpose();
    s.N.row(i) = nrm.transpose();
    s.edge_distance[i] = std::min(h - std::abs(a), h - std::abs(b));
  }
  return s;
}

// Uniform on the closed surface of a U-shaped prism: the polygon
//   (0,0) (3,0) (3,3) (a+w,3) (a+w,1) (a,1) (a,3) (0,3)
// (a slot of width w from x = a, open at y = 3) extruded over z in [0, 1]. The centroid of the
// solid lies in the slot, so normals oriented towards or away from it are wrong on the slot walls.
inline Samples SampleU(int n, double a, double w, Rng& rng) {
  const Eigen::Vector2d poly[8] = {{0, 0},     {3, 0}, {3, 3}, {a + w, 3},
                                   {a + w, 1}, {a, 1}, {a, 3}, {0, 3}};
  double perimeter = 0.0;
  double len[8];
  for (int e = 0; e < 8; ++e) {
    len[e] = (poly[(e + 1) % 8] - poly[e]).norm();
    perimeter += len[e];
  }
  const double cap = 9.0 - 2.0 * w;  // area of the polygon
  const double total = perimeter + 2.0 * cap;
  Samples s{Eigen::MatrixX3d(n, 3), Eigen::MatrixX3d(n, 3), Eigen::VectorXd::Constant(n, INFINITY)};
  for (int i = 0; i < n; ++i) {
    double t = Uniform01(rng) * total;
    Eigen::Vector3d p, nrm;
    if (t < perimeter) {
      int e = 0;
      while (e < 7 && t > len[e]) t -= len[e++];
      const Eigen::Vector2d d = (poly[(e + 1) % 8] - poly[e]) / len[e];
      const Eigen::Vector2d q = poly[e] + std::min(t, len[e]) * d;
      p = Eigen::Vector3d(q.x(), q.y(), Uniform01(rng));
      nrm = Eigen::Vector3d(d.y(), -d.x(), 0.0);  // counter-clockwise polygon: right of d
    } else {
      const bool top = t - perimeter > cap;
      double x, y;
      do {
        x = 3 * Uniform01(rng);
        y = 3 * Uniform01(rng);
      } while (x > a && x < a + w && y > 1);
      p = Eigen::Vector3d(x, y, top ? 1.0 : 0.0);
      nrm = Eigen::Vector3d(0, 0, top ? 1.0 : -1.0);
    }
    s.P.row(i) = p.transpose();
    s.N.row(i) = nrm.transpose();
  }
  return s;
}

}  // namespace trigrasp::cloud::testing
