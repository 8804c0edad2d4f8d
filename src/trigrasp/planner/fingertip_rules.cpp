// The fingertip's reach (internal/fingertip_rules.h): CGAL's AABB tree of the mesh's triangles,
// asked for the squared distance from a fingertip's centre.
#include "trigrasp/planner/internal/fingertip_rules.h"

#include <cmath>
#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "trigrasp/check.h"

namespace trigrasp::internal {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Triangle3 = Kernel::Triangle_3;
using Triangles = std::vector<Triangle3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point3 ToCgal(const Eigen::Vector3d& v) { return Point3(v.x(), v.y(), v.z()); }

}  // namespace

struct FingertipReach::Tree {
  Triangles triangles;
  AabbTree tree;
};

FingertipReach::FingertipReach(const TriangleMesh& mesh, double radius)
    : tree_(std::make_unique<Tree>()), radius_(radius) {
  TRIGRASP_CHECK(radius > 0.0 && std::isfinite(radius), "a fingertip radius that is not > 0");
  tree_->triangles.reserve(static_cast<std::size_t>(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto corner = [&](int k) {
      return ToCgal(mesh.vertices().row(mesh.faces()(f, k)).transpose());
    };
    tree_->triangles.emplace_back(corner(0), corner(1), corner(2));
  }
  tree_->tree.insert(tree_->triangles.begin(), tree_->triangles.end());
  tree_->tree.accelerate_distance_queries();
}

FingertipReach::~FingertipReach() = default;

bool FingertipReach::Reaches(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const {
  if (tree_->triangles.empty()) return true;
  const Eigen::Vector3d centre = p + radius_ * n;
  const double clear = radius_ * (1.0 - 1e-9);
  return CGAL::to_double(tree_->tree.squared_distance(ToCgal(centre))) >= clear * clear;
}

}  // namespace trigrasp::internal
