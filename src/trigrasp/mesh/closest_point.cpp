#include "trigrasp/mesh/closest_point.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace trigrasp {
namespace {

// A brute force over the faces: the callers ask once per contact of a finished plan, or once per
// point when a cloud is compared with its mesh, which on the paper's meshes (thousands of faces)
// takes milliseconds to a second. Callers that ask many times of one mesh keep a ClosestPoints.
template <typename Wanted>
SurfacePoint Nearest(const TriangleMesh& mesh, const Eigen::Vector3d& p, Wanted wanted) {
  SurfacePoint best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (!wanted(f)) continue;
    const SurfacePoint s = ProjectToFace(mesh, f, p);
    const double d2 = (s.Position(mesh) - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = s;
    }
  }
  return best;
}

}  // namespace

SurfacePoint ClosestPoint(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  return Nearest(mesh, p, [](int) { return true; });
}

SurfacePoint ClosestPointOnPatch(const TriangleMesh& mesh, int patch, const Eigen::Vector3d& p) {
  const std::vector<int>& ids = mesh.patch_ids();
  return Nearest(mesh, p, [&](int f) { return ids.empty() || ids[f] == patch; });
}

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

struct ClosestPoints::Tree {
  Triangles triangles;
  AabbTree tree;
  double tiny = 0.0;  // a length below the mesh's rounding, for a point on the surface
};

ClosestPoints::ClosestPoints(const TriangleMesh& mesh)
    : mesh_(mesh), tree_(std::make_unique<Tree>()) {
  tree_->triangles.reserve(static_cast<std::size_t>(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto corner = [&](int k) {
      const auto v = mesh.vertices().row(mesh.faces()(f, k));
      return Kernel::Point_3(v(0), v(1), v(2));
    };
    tree_->triangles.emplace_back(corner(0), corner(1), corner(2));
  }
  tree_->tree.insert(tree_->triangles.begin(), tree_->triangles.end());
  tree_->tree.accelerate_distance_queries();
  tree_->tiny = 1e-12 * (mesh.bbox_max() - mesh.bbox_min()).norm();
}

ClosestPoints::~ClosestPoints() = default;

double ClosestPoints::Distance(const Eigen::Vector3d& p) const {
  if (tree_->triangles.empty()) return std::numeric_limits<double>::infinity();
  return std::sqrt(
      CGAL::to_double(tree_->tree.squared_distance(Kernel::Point_3(p.x(), p.y(), p.z()))));
}

SurfacePoint ClosestPoints::operator()(const Eigen::Vector3d& p) const {
  if (tree_->triangles.empty()) return SurfacePoint();
  // The tree's distance (its constructions are rounded), then every face whose box meets the
  // box of that radius and a little more, each measured as ClosestPoint measures it: the lowest
  // face at the least distance, as its scan in face order takes.
  const double r = Distance(p) * (1.0 + 1e-7) + tree_->tiny;
  std::vector<Triangles::const_iterator> near;
  tree_->tree.all_intersected_primitives(
      CGAL::Bbox_3(p.x() - r, p.y() - r, p.z() - r, p.x() + r, p.y() + r, p.z() + r),
      std::back_inserter(near));
  std::vector<int> faces;
  faces.reserve(near.size());
  for (const auto& it : near) {
    faces.push_back(static_cast<int>(std::distance(tree_->triangles.cbegin(), it)));
  }
  std::sort(faces.begin(), faces.end());
  SurfacePoint best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const int f : faces) {
    const SurfacePoint s = ProjectToFace(mesh_, f, p);
    const double d2 = (s.Position(mesh_) - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = s;
    }
  }
  return best;
}

}  // namespace trigrasp
