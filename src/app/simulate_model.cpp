// The object's model for the physics: its mass properties from signed tetrahedra and the thin
// convex prisms that stand in for its triangles (simulate_physics.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <Eigen/Geometry>

#include "app/simulate_physics.h"
#include "trigrasp/check.h"
#include "trigrasp/error.h"

namespace trigrasp::app {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Triangle3 = Kernel::Triangle_3;
using Triangles = std::vector<Triangle3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point3 ToCgal(const Eigen::Vector3d& v) { return Point3(v.x(), v.y(), v.z()); }

Eigen::Vector3d Vertex(const TriangleMesh& mesh, int f, int k) {
  return mesh.vertices().row(mesh.faces()(f, k)).transpose();
}

}  // namespace

MassProperties PolyhedronMassProperties(const TriangleMesh& mesh, double density) {
  // About the bounding box's centre, for rounding's sake; shifted to the centre of mass after.
  const Eigen::Vector3d o = 0.5 * (mesh.bbox_min() + mesh.bbox_max());
  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral of x x^T over the solid
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = Vertex(mesh, f, 0) - o, b = Vertex(mesh, f, 1) - o,
                          c = Vertex(mesh, f, 2) - o;
    const double det = a.dot(b.cross(c));  // 6 x the signed volume of (o, a, b, c)
    volume += det / 6.0;
    first += det / 24.0 * (a + b + c);
    const Eigen::Vector3d s = a + b + c;
    second += det / 120.0 *
              (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  MassProperties p;
  p.volume = volume;
  p.mass = density * volume;
  const Eigen::Vector3d com = first / volume;
  p.center_of_mass = o + com;
  const Eigen::Matrix3d central = density * (second - volume * com * com.transpose());
  p.inertia = central.trace() * Eigen::Matrix3d::Identity() - central;
  return p;
}

Eigen::VectorXd PrismDepths(const TriangleMesh& mesh, double nominal_depth, double wall_fraction) {
  Triangles triangles;
  triangles.reserve(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    triangles.emplace_back(ToCgal(Vertex(mesh, f, 0)), ToCgal(Vertex(mesh, f, 1)),
                           ToCgal(Vertex(mesh, f, 2)));
  }
  AabbTree tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();
  Eigen::VectorXd depth(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d n = mesh.face_normals().row(f).transpose();
    const Eigen::Vector3d centroid =
        (Vertex(mesh, f, 0) + Vertex(mesh, f, 1) + Vertex(mesh, f, 2)) / 3.0;
    double wall = std::numeric_limits<double>::infinity();
    for (int k = -1; k < 3; ++k) {
      const Eigen::Vector3d start =
          k < 0
              ? centroid
              : Eigen::Vector3d(Vertex(mesh, f, k) + kPrismInset * (centroid - Vertex(mesh, f, k)));
      // The ray starts on face f, which it leaves at once; every other triangle it meets counts
      // (a neighbour through a shared edge only where the wall is that thin).
      const Kernel::Ray_3 ray(ToCgal(start), ToCgal(start - n));
      std::vector<AabbTree::Intersection_and_primitive_id<Kernel::Ray_3>::Type> hits;
      tree.all_intersections(ray, std::back_inserter(hits));
      for (const auto& hit : hits) {
        const int g = static_cast<int>(hit.second - triangles.begin());
        if (g == f) continue;
        if (const Point3* p = boost::get<Point3>(&hit.first)) {
          const double t = (Eigen::Vector3d(p->x(), p->y(), p->z()) - start).norm();
          wall = std::min(wall, t);
        } else if (const Kernel::Segment_3* s = boost::get<Kernel::Segment_3>(&hit.first)) {
          for (const Point3& q : {s->source(), s->target()}) {
            wall = std::min(wall, (Eigen::Vector3d(q.x(), q.y(), q.z()) - start).norm());
          }
        }
      }
    }
    depth(f) = std::min(nominal_depth, wall_fraction * wall);
  }
  return depth;
}

Eigen::Matrix<double, 6, 3> PrismVertices(const TriangleMesh& mesh, int f, double depth) {
  const Eigen::Vector3d n = mesh.face_normals().row(f).transpose();
  const Eigen::Vector3d centroid =
      (Vertex(mesh, f, 0) + Vertex(mesh, f, 1) + Vertex(mesh, f, 2)) / 3.0;
  Eigen::Matrix<double, 6, 3> out;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d v = Vertex(mesh, f, k);
    out.row(k) = v.transpose();
    out.row(3 + k) = (v + kPrismInset * (centroid - v) - depth * n).transpose();
  }
  return out;
}

}  // namespace trigrasp::app
