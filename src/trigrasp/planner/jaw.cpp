// The parallel-jaw gripper (jaw.h): the scene of the mesh's triangles in CGAL's AABB tree, the
// jaw's rules for Algorithm 1, and the planner.
#include "trigrasp/planner/jaw.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <vector>

#include <Eigen/Geometry>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include "trigrasp/check.h"
#include "trigrasp/error.h"
#include "trigrasp/format_number.h"
#include "trigrasp/planner/internal/grasp_rules.h"
#include "trigrasp/planner/internal/plan_with_rules.h"

namespace trigrasp {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Triangle3 = Kernel::Triangle_3;
using Triangles = std::vector<Triangle3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;

namespace {

Point3 ToCgal(const Eigen::Vector3d& v) { return Point3(v.x(), v.y(), v.z()); }
Eigen::Vector3d ToEigen(const Point3& p) { return Eigen::Vector3d(p.x(), p.y(), p.z()); }

// One vertex of each connected part of the mesh (parts joined by a shared vertex are one).
std::vector<int> PartRepresentatives(const TriangleMesh& mesh) {
  std::vector<int> parent(mesh.num_vertices());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int k = 1; k < 3; ++k) {
      const int a = find(mesh.faces()(f, 0)), b = find(mesh.faces()(f, k));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<bool> used(mesh.num_vertices(), false);
  for (int f = 0; f < mesh.num_faces(); ++f) used[mesh.faces()(f, 0)] = true;
  std::vector<int> out;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (used[v] && find(v) == v) out.push_back(v);
  }
  return out;
}

}  // namespace

struct JawScene::Tree {
  Triangles triangles;
  AabbTree tree;
  std::vector<Eigen::Vector3d> part_points;  // a vertex of each connected part
  // The faces in the order the tree's traversals meet them (its leaves from left to right), each
  // with a ball about its centroid through its farthest corner, held in that order.
  std::vector<int> leaf_order;
  std::vector<Eigen::Vector3d> ball_centres;
  std::vector<double> ball_radii;
  // A hierarchy of balls over that order, split as the tree splits its nodes (the first half of
  // a node's faces to the left), each ball holding its faces' balls; nodes[0] is the root.
  struct Ball {
    Eigen::Vector3d centre;
    double radius = 0.0;
    int begin = 0, end = 0;     // its faces, positions in leaf_order
    int left = -1, right = -1;  // children, none for a leaf
  };
  static constexpr int kLeafFaces = 4;
  std::vector<Ball> nodes;

  int Build(int begin, int end) {
    const int at = static_cast<int>(nodes.size());
    nodes.emplace_back();
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int i = begin; i < end; ++i) centre += ball_centres[static_cast<std::size_t>(i)];
    centre /= static_cast<double>(end - begin);
    double radius = 0.0;
    for (int i = begin; i < end; ++i) {
      const std::size_t f = static_cast<std::size_t>(i);
      radius = std::max(radius, (ball_centres[f] - centre).norm() + ball_radii[f]);
    }
    nodes[static_cast<std::size_t>(at)].centre = centre;
    nodes[static_cast<std::size_t>(at)].radius = radius;
    nodes[static_cast<std::size_t>(at)].begin = begin;
    nodes[static_cast<std::size_t>(at)].end = end;
    if (end - begin > kLeafFaces) {
      const int mid = begin + (end - begin) / 2;
      const int left = Build(begin, mid);
      const int right = Build(mid, end);
      nodes[static_cast<std::size_t>(at)].left = left;
      nodes[static_cast<std::size_t>(at)].right = right;
    }
    return at;
  }

  // Calls face(i) for the positions i in leaf_order, in order, of the faces in no ball for which
  // skip(centre, radius) holds, until face returns true; returns whether one did.
  template <typename Skip, typename Face>
  bool Walk(const Skip& skip, const Face& face) const {
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Ball& b = nodes[static_cast<std::size_t>(stack[--top])];
      if (skip(b.centre, b.radius)) continue;
      if (b.left < 0) {
        for (int i = b.begin; i < b.end; ++i) {
          const std::size_t f = static_cast<std::size_t>(i);
          if (b.end - b.begin > 1 && skip(ball_centres[f], ball_radii[f])) continue;
          if (face(f)) return true;
        }
      } else {
        TRIGRASP_CHECK(top + 2 <= 64, "the ball hierarchy is balanced");
        stack[top++] = b.right;
        stack[top++] = b.left;
      }
    }
    return false;
  }
};

// A gripper mesh in the grasp frame: its faces in an AABB tree and a closed surface for the
// inside test, and the surface of its sweep along -z (its path in) as triangles to meet the
// object with.
struct JawScene::Gripper {
  Triangles faces;  // the mesh
  AabbTree tree;    // of faces
  SurfaceMesh surface;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel>> side;
  // What bounds the swept mesh: the mesh, the mesh moved back by the reach, and the sweep of each
  // edge between a face turned towards +z and one turned away (or sideways): a silhouette edge.
  std::vector<std::array<Eigen::Vector3d, 3>> swept;
  double reach = 0.0;
};

namespace {

// Whether the gripper mesh of `o`, if any, is one: finite vertices, faces indexing them, closed
// (each edge in two faces), and an invertible affine transform; otherwise says why in *why.
bool GripperMeshValid(const JawOptions& o, std::ostringstream* why) {
  const Eigen::Matrix4d& T = o.gripper_transform;
  if (!T.allFinite() || T.row(3) != Eigen::RowVector4d(0, 0, 0, 1) ||
      !(std::abs(T.topLeftCorner<3, 3>().determinant()) > 0.0)) {
    *why << "gripper_transform must be a finite affine 4x4 (last row 0 0 0 1) with an invertible "
            "3x3 part";
    return false;
  }
  if (o.gripper_faces.rows() == 0) return true;
  if (!o.gripper_vertices.allFinite()) {
    *why << "gripper_vertices must be finite";
    return false;
  }
  const int n = static_cast<int>(o.gripper_vertices.rows());
  if (o.gripper_faces.minCoeff() < 0 || o.gripper_faces.maxCoeff() >= n) {
    *why << "gripper_faces must index gripper_vertices' " << n << " rows";
    return false;
  }
  std::map<std::pair<int, int>, int> edges;
  for (int f = 0; f < o.gripper_faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = o.gripper_faces(f, k), b = o.gripper_faces(f, (k + 1) % 3);
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  long open = 0;
  for (const auto& [edge, count] : edges) open += count == 2 ? 0 : 1;
  if (open > 0) {
    *why << "gripper_faces must close the gripper mesh (each edge in two faces), got " << open
         << " edges in one face or in more than two";
    return false;
  }
  return true;
}

}  // namespace

bool JawOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  why.precision(17);
  if (!(max_width > 0.0) || !std::isfinite(max_width))
    why << "max_width must be finite and > 0, got " << max_width;
  else if (!(min_width >= 0.0 && min_width <= max_width))
    why << "min_width must be in [0, max_width = " << max_width << "], got " << min_width;
  else if (!(finger_depth > 0.0) || !std::isfinite(finger_depth))
    why << "finger_depth must be finite and > 0, got " << finger_depth;
  else if (!(finger_width > 0.0) || !std::isfinite(finger_width))
    why << "finger_width must be finite and > 0, got " << finger_width;
  else if (!(finger_thickness > 0.0) || !std::isfinite(finger_thickness))
    why << "finger_thickness must be finite and > 0, got " << finger_thickness;
  else if (!(palm_length >= 0.0) || !std::isfinite(palm_length))
    why << "palm_length must be finite and >= 0, got " << palm_length;
  else if (!(palm_width >= 0.0) || !std::isfinite(palm_width))
    why << "palm_width must be finite and >= 0, got " << palm_width;
  else if (!(palm_depth >= 0.0) || !std::isfinite(palm_depth))
    why << "palm_depth must be finite and >= 0, got " << palm_depth;
  else if (approaches < 1 || approaches > 360)
    why << "approaches must be in [1, 360], got " << approaches;
  else if (GripperMeshValid(*this, &why))
    return true;
  if (error) *error = why.str();
  return false;
}

JawScene::JawScene(const TriangleMesh& mesh, const JawOptions& options)
    : mesh_(mesh), options_(options), tree_(std::make_unique<Tree>()) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  if (mesh.num_faces() == 0) throw InputError("the mesh has no faces");
  size_ = (mesh.bbox_max() - mesh.bbox_min()).norm();
  const auto& V = mesh.vertices();
  const auto& F = mesh.faces();
  tree_->triangles.reserve(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    tree_->triangles.emplace_back(ToCgal(V.row(F(f, 0)).transpose()),
                                  ToCgal(V.row(F(f, 1)).transpose()),
                                  ToCgal(V.row(F(f, 2)).transpose()));
  }
  tree_->tree.insert(tree_->triangles.begin(), tree_->triangles.end());
  tree_->tree.build();
  // Every face meets the tree's bounding box, so a traversal with it lists all, in leaf order.
  std::vector<Triangles::const_iterator> leaves;
  tree_->tree.all_intersected_primitives(tree_->tree.bbox(), std::back_inserter(leaves));
  for (const auto& leaf : leaves) {
    tree_->leaf_order.push_back(static_cast<int>(std::distance(tree_->triangles.cbegin(), leaf)));
  }
  std::vector<int> sorted = tree_->leaf_order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> all(static_cast<std::size_t>(mesh.num_faces()));
  std::iota(all.begin(), all.end(), 0);
  TRIGRASP_CHECK(sorted == all, "the AABB tree's traversal lists each face once");
  for (const int f : tree_->leaf_order) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose(), b = V.row(F(f, 1)).transpose(),
                          c = V.row(F(f, 2)).transpose();
    const Eigen::Vector3d centre = (a + b + c) / 3;
    tree_->ball_centres.push_back(centre);
    tree_->ball_radii.push_back(
        std::max({(a - centre).norm(), (b - centre).norm(), (c - centre).norm()}));
  }
  tree_->Build(0, static_cast<int>(tree_->leaf_order.size()));
  for (const int v : PartRepresentatives(mesh)) tree_->part_points.push_back(V.row(v).transpose());
  if (options.gripper_faces.rows() > 0) {
    gripper_ = std::make_unique<Gripper>();
    Gripper& g = *gripper_;
    g.reach = size_;
    const Eigen::Matrix3d A = options.gripper_transform.topLeftCorner<3, 3>();
    const Eigen::Vector3d t = options.gripper_transform.topRightCorner<3, 1>();
    std::vector<SurfaceMesh::Vertex_index> handles;
    std::vector<Eigen::Vector3d> points;
    for (int v = 0; v < options.gripper_vertices.rows(); ++v) {
      points.push_back(A * options.gripper_vertices.row(v).transpose() + t);
      handles.push_back(g.surface.add_vertex(ToCgal(points.back())));
    }
    // Each edge's faces' normals along z: an edge whose faces' signs differ is a silhouette.
    std::map<std::pair<int, int>, std::vector<double>> edge_z;
    const Eigen::Vector3d down = -g.reach * Eigen::Vector3d::UnitZ();
    for (int f = 0; f < options.gripper_faces.rows(); ++f) {
      const Eigen::Vector3i F3 = options.gripper_faces.row(f).transpose();
      const Eigen::Vector3d &a = points[F3[0]], &b = points[F3[1]], &c = points[F3[2]];
      const Eigen::Vector3d normal = (b - a).cross(c - a);
      if (!(normal.norm() > 0.0)) continue;  // a degenerate face bounds nothing
      g.faces.emplace_back(ToCgal(a), ToCgal(b), ToCgal(c));
      if (g.surface.add_face(handles[F3[0]], handles[F3[1]], handles[F3[2]]) ==
          SurfaceMesh::null_face()) {
        throw InputError(
            "gripper_faces: the gripper mesh is not an oriented manifold surface (face " +
            std::to_string(f) + ")");
      }
      g.swept.push_back({a, b, c});
      g.swept.push_back({a + down, b + down, c + down});
      for (int k = 0; k < 3; ++k) {
        const int u = F3[k], w = F3[(k + 1) % 3];
        edge_z[{std::min(u, w), std::max(u, w)}].push_back(normal.normalized().z());
      }
    }
    for (const auto& [edge, z] : edge_z) {
      const bool silhouette = z.size() != 2 || z[0] * z[1] <= 0.0;
      const Eigen::Vector3d &a = points[edge.first], &b = points[edge.second];
      // An edge along z sweeps no area.
      if (!silhouette || !((b - a).cross(Eigen::Vector3d::UnitZ()).norm() > 1e-12 * size_)) {
        continue;
      }
      g.swept.push_back({a, b, b + down});
      g.swept.push_back({a, b + down, a + down});
    }
    g.tree.insert(g.faces.begin(), g.faces.end());
    g.tree.build();
    g.side = std::make_unique<CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel>>(g.surface);
    (*g.side)(Point3(0, 0, 0));  // builds its tree now, not on the first (concurrent) query
  }
}

JawScene::~JawScene() = default;

std::optional<std::pair<SurfacePoint, SurfacePoint>> JawScene::LineContacts(
    const Eigen::Vector3d& p, const Eigen::Vector3d& d) const {
  const Eigen::Vector3d u = d.normalized();
  const Point3 from = ToCgal(p), to = ToCgal(p + u);
  const Kernel::Line_3 line(from, to);
  // The faces the line meets, as the tree's all_intersections lists them (its leaves in order,
  // each face's intersection with the line), without its boxes' costly tests: the faces of a
  // ball the line passes wide of, by a margin far above the rounding of the distance, cannot
  // meet it.
  const Eigen::Vector3d along = (ToEigen(to) - p).normalized();
  const double margin = 1e-9 * (size_ + p.lpNorm<Eigen::Infinity>());
  auto wide_of = [&](const Eigen::Vector3d& centre, double radius) {
    const Eigen::Vector3d w = centre - p;
    return (w - w.dot(along) * along).squaredNorm() > (radius + margin) * (radius + margin);
  };
  const auto intersect = Kernel().intersect_3_object();
  using Hit = AabbTree::Intersection_and_primitive_id<Kernel::Line_3>::Type;
  std::vector<Hit> hits;
  tree_->Walk(wide_of, [&](std::size_t i) {
    const auto face = tree_->triangles.cbegin() + tree_->leaf_order[i];
    if (auto hit = intersect(line, *face)) hits.emplace_back(std::move(*hit), face);
    return false;
  });
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  int lo_face = -1, hi_face = -1;
  Eigen::Vector3d lo_point, hi_point;
  auto take = [&](const Point3& q, int face) {
    const Eigen::Vector3d x = ToEigen(q);
    const double t = (x - p).dot(u);
    if (t < lo) lo = t, lo_face = face, lo_point = x;
    if (t > hi) hi = t, hi_face = face, hi_point = x;
  };
  for (const Hit& hit : hits) {
    const int face = static_cast<int>(std::distance(
        tree_->triangles.cbegin(), static_cast<Triangles::const_iterator>(hit.second)));
    if (const Point3* q = boost::get<Point3>(&hit.first)) {
      take(*q, face);
    } else if (const Kernel::Segment_3* s = boost::get<Kernel::Segment_3>(&hit.first)) {
      take(s->source(), face);
      take(s->target(), face);
    }
  }
  if (lo_face < 0 || !(hi - lo > 0.0)) return std::nullopt;
  return std::make_pair(ProjectToFace(mesh_, lo_face, lo_point),
                        ProjectToFace(mesh_, hi_face, hi_point));
}

std::optional<std::pair<SurfacePoint, SurfacePoint>> JawScene::ClosingContacts(
    const Eigen::Vector3d& mid, const Eigen::Vector3d& x) const {
  const Eigen::Vector3d u = x.normalized();
  const Eigen::Vector3d from = mid - (options_.max_width / 2) * u;
  const Kernel::Segment_3 segment(ToCgal(from), ToCgal(mid + (options_.max_width / 2) * u));
  using Hit = AabbTree::Intersection_and_primitive_id<Kernel::Segment_3>::Type;
  std::vector<Hit> hits;
  tree_->tree.all_intersections(segment, std::back_inserter(hits));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  int lo_face = -1, hi_face = -1;
  Eigen::Vector3d lo_point, hi_point;
  auto take = [&](const Point3& q, int face) {
    const Eigen::Vector3d p = ToEigen(q);
    const double t = (p - from).dot(u);
    // The lowest face on a tie, so that the result does not depend on the tree's order.
    if (t < lo || (t == lo && face < lo_face)) lo = t, lo_face = face, lo_point = p;
    if (t > hi || (t == hi && face < hi_face)) hi = t, hi_face = face, hi_point = p;
  };
  for (const Hit& hit : hits) {
    const int face = static_cast<int>(std::distance(
        tree_->triangles.cbegin(), static_cast<Triangles::const_iterator>(hit.second)));
    if (const Point3* q = boost::get<Point3>(&hit.first)) {
      take(*q, face);
    } else if (const Kernel::Segment_3* s = boost::get<Kernel::Segment_3>(&hit.first)) {
      take(s->source(), face);
      take(s->target(), face);
    }
  }
  if (lo_face < 0 || !(hi - lo > 0.0)) return std::nullopt;
  return std::make_pair(ProjectToFace(mesh_, lo_face, lo_point),
                        ProjectToFace(mesh_, hi_face, hi_point));
}

std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> JawBoxes(const JawOptions& o,
                                                                  double reach) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;
  const double x0 = o.max_width / 2, x1 = o.max_width / 2 + o.finger_thickness;
  for (const double side : {-1.0, 1.0}) {
    boxes.emplace_back(
        Eigen::Vector3d(side > 0 ? x0 : -x1, -o.finger_width / 2, -(o.finger_depth / 2 + reach)),
        Eigen::Vector3d(side > 0 ? x1 : -x0, o.finger_width / 2, o.finger_depth / 2));
  }
  if (o.palm_width > 0.0) {
    const double half = std::max(o.palm_length / 2, x1);
    boxes.emplace_back(
        Eigen::Vector3d(-half, -o.palm_width / 2, -(o.finger_depth / 2 + o.palm_depth + reach)),
        Eigen::Vector3d(half, o.palm_width / 2, -o.finger_depth / 2));
  }
  return boxes;
}

std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> JawScene::GripperBoxes() const {
  return JawBoxes(options_, size_);  // the path in: back along -z past the bounding box
}

bool JawScene::MeshGripperCollides(const JawPose& pose) const {
  const Gripper& g = *gripper_;
  const Eigen::Matrix3d R = pose.pose.topLeftCorner<3, 3>();
  const Eigen::Vector3d origin = pose.pose.topRightCorner<3, 1>();
  // The swept gripper's bounding box first: an object meeting none of it meets nothing.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  std::vector<std::array<Point3, 3>> world(g.swept.size());
  for (std::size_t i = 0; i < g.swept.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = origin + R * g.swept[i][k];
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      world[i][k] = ToCgal(p);
    }
  }
  if (!tree_->tree.do_intersect(CGAL::Bbox_3(lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()))) {
    return false;
  }
  // A part of the mesh wholly inside the swept gripper: its point p is inside the mesh moved
  // back by some t in [0, reach], that is p inside the mesh or the segment p .. p + reach z
  // meeting the mesh's surface.
  for (const Eigen::Vector3d& v : tree_->part_points) {
    const Eigen::Vector3d local = R.transpose() * (v - origin);
    if ((*g.side)(ToCgal(local)) != CGAL::ON_UNBOUNDED_SIDE) return true;
    const Kernel::Segment_3 up(ToCgal(local), ToCgal(local + g.reach * Eigen::Vector3d::UnitZ()));
    if (g.tree.do_intersect(up)) return true;
  }
  for (const auto& t : world) {
    const Triangle3 triangle(t[0], t[1], t[2]);
    if (!triangle.is_degenerate() && tree_->tree.do_intersect(triangle)) return true;
  }
  return false;
}

bool JawScene::FingersCollide(const JawPose& pose) const {
  if (gripper_) return MeshGripperCollides(pose);
  const Eigen::Matrix3d R = pose.pose.topLeftCorner<3, 3>();
  const Eigen::Vector3d origin = pose.pose.topRightCorner<3, 1>();
  const auto boxes = GripperBoxes();
  const auto& V = mesh_.vertices();
  const auto& F = mesh_.faces();
  // A margin far above the rounding of the box's corners and of points' coordinates in the
  // gripper's frame (about 1e-16 of these lengths), so that a point classified against the box
  // with it is on the same side of the box's exact faces (the triangles below) as of the box.
  double extent = size_ + origin.lpNorm<Eigen::Infinity>();
  for (const auto& [lo, hi] : boxes) {
    extent = std::max({extent, lo.lpNorm<Eigen::Infinity>(), hi.lpNorm<Eigen::Infinity>()});
  }
  const double margin = 1e-9 * extent;
  const std::size_t num_vertices = static_cast<std::size_t>(V.rows());
  // Per vertex, once asked for in a box: the box's sides it is beyond by more than the margin (a
  // bit each, 1 << 7 for not yet asked), and whether it is inside by more than the margin.
  constexpr unsigned char kUnknown = 1 << 7;
  std::vector<unsigned char> outside(num_vertices);
  std::vector<char> inside(num_vertices);
  std::vector<int> unsure;
  for (const auto& [lo, hi] : boxes) {
    // A part of the mesh wholly inside the box meets none of its faces.
    for (const Eigen::Vector3d& v : tree_->part_points) {
      const Eigen::Vector3d local = R.transpose() * (v - origin);
      if ((local.array() >= lo.array()).all() && (local.array() <= hi.array()).all()) return true;
    }
    std::fill(outside.begin(), outside.end(), kUnknown);
    auto classify = [&](int v) {
      const std::size_t i = static_cast<std::size_t>(v);
      if (outside[i] == kUnknown) {
        const Eigen::Vector3d p = R.transpose() * (V.row(v).transpose() - origin);
        unsigned char bits = 0;
        bool in = true;
        for (int k = 0; k < 3; ++k) {
          bits |= static_cast<unsigned char>((p[k] < lo[k] - margin) << (2 * k));
          bits |= static_cast<unsigned char>((p[k] > hi[k] + margin) << (2 * k + 1));
          in = in && p[k] > lo[k] + margin && p[k] < hi[k] - margin;
        }
        outside[i] = bits;
        inside[i] = in;
      }
      return i;
    };
    // The exact test below asks whether a face of the mesh meets a face of the box. A face beyond
    // one side of the box, or within it, meets none; a face with a vertex within and one beyond
    // has an edge through the box's closed surface, so it meets one. The others are asked. The
    // faces of a ball beyond a side or within are settled at once.
    unsure.clear();
    auto settled = [&](const Eigen::Vector3d& world, double r) {
      const Eigen::Vector3d centre = R.transpose() * (world - origin);
      return (centre.array() + r < lo.array() - margin).any() ||
             (centre.array() - r > hi.array() + margin).any() ||
             ((centre.array() - r > lo.array() + margin).all() &&
              (centre.array() + r < hi.array() - margin).all());
    };
    const bool crossing = tree_->Walk(settled, [&](std::size_t i) {
      const int f = tree_->leaf_order[i];
      const std::size_t a = classify(F(f, 0)), b = classify(F(f, 1)), c = classify(F(f, 2));
      if ((outside[a] & outside[b] & outside[c]) != 0) return false;
      const int within = inside[a] + inside[b] + inside[c];
      if (within == 3) return false;
      if (within > 0 && (outside[a] | outside[b] | outside[c]) != 0) return true;
      unsure.push_back(f);
      return false;
    });
    if (crossing) return true;
    if (unsure.empty()) continue;
    Point3 c[8];
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                                   (k & 4) ? hi.z() : lo.z());
      c[k] = ToCgal(origin + R * corner);
    }
    // The box's six faces, two triangles each (corner k has bit 0 for x, 1 for y, 2 for z).
    static constexpr int kFaces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                         {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
    std::array<Triangle3, 12> sides;
    for (int q = 0; q < 6; ++q) {
      const int* r = kFaces[q];
      sides[2 * q] = Triangle3(c[r[0]], c[r[1]], c[r[2]]);
      sides[2 * q + 1] = Triangle3(c[r[0]], c[r[2]], c[r[3]]);
    }
    for (const int f : unsure) {
      const Triangle3& face = tree_->triangles[static_cast<std::size_t>(f)];
      for (const Triangle3& side : sides) {
        if (CGAL::do_intersect(side, face)) return true;
      }
    }
  }
  return false;
}

bool JawScene::LineClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  const JawOptions& o = options_;
  const double width = (b - a).norm();
  if (!(width > 0.0)) return false;
  const Eigen::Vector3d x = (b - a) / width;
  const Eigen::Vector3d mid = (a + b) / 2;
  const double eps = 1e-7 * size_;
  if (o.max_width / 2 - width / 2 > eps) {
    const Kernel::Segment_3 to_a(ToCgal(a - eps * x), ToCgal(mid - (o.max_width / 2) * x));
    const Kernel::Segment_3 to_b(ToCgal(b + eps * x), ToCgal(mid + (o.max_width / 2) * x));
    if (tree_->tree.do_intersect(to_a) || tree_->tree.do_intersect(to_b)) return false;
  }
  return true;
}

JawPose JawScene::PoseAt(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double angle) const {
  const double width = (b - a).norm();
  TRIGRASP_CHECK(width > 0.0, "a jaw's pose needs two distinct contacts");
  const Eigen::Vector3d x = (b - a) / width;
  const Eigen::Vector3d mid = (a + b) / 2;
  // The preferred approach: from outside towards the centre of mass, square to the axis.
  Eigen::Vector3d z0 = mesh_.center_of_mass() - mid;
  z0 -= z0.dot(x) * x;
  if (z0.norm() < 1e-9 * size_) {
    Eigen::Index least;
    x.cwiseAbs().minCoeff(&least);
    z0 = x.cross(Eigen::Vector3d::Unit(least));
  }
  z0.normalize();
  const Eigen::Vector3d w0 = x.cross(z0);
  JawPose pose;
  pose.width = width;
  pose.axis = x;
  pose.approach = std::cos(angle) * z0 + std::sin(angle) * w0;
  pose.approach_index = 0;
  pose.pose.setIdentity();
  pose.pose.block<3, 1>(0, 0) = x;
  pose.pose.block<3, 1>(0, 1) = pose.approach.cross(x);
  pose.pose.block<3, 1>(0, 2) = pose.approach;
  pose.pose.block<3, 1>(0, 3) = mid;
  return pose;
}

std::optional<JawPose> JawScene::Pose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  const JawOptions& o = options_;
  const double width = (b - a).norm();
  if (!(width > 0.0) || width < o.min_width || width > o.max_width) return std::nullopt;
  if (!LineClear(a, b)) return std::nullopt;
  const double step = 2 * M_PI / o.approaches;
  // 0, +1, -1, +2, -2, ...: nearest to the preferred direction first.
  for (int k = 0; k < o.approaches; ++k) {
    const int index = (k + 1) / 2 * (k % 2 == 1 ? 1 : -1);
    JawPose pose = PoseAt(a, b, index * step);
    pose.approach_index = (index + o.approaches) % o.approaches;
    if (!FingersCollide(pose)) return pose;
  }
  return std::nullopt;
}

namespace internal {
namespace {

// A jaw's rules for Algorithm 1 (grasp_rules.h): antipodal draws within the opening range, and
// only pairs the jaw admits (JawScene::Pose) kept.
class JawRules final : public GraspRules<SurfacePoint> {
 public:
  JawRules(const JawScene& scene, const GraspSurface& surface, double mu)
      : scene_(scene), surface_(surface), cone_cos_(1.0 / std::sqrt(1.0 + mu * mu)) {}

  bool Draw(const GraspSurface& surface, int fingers, Rng& rng,
            std::vector<SurfacePoint>* grasp) const override {
    TRIGRASP_CHECK(fingers == 2, "a jaw has two contacts");
    for (int attempt = 0; attempt < kJawDrawAttempts; ++attempt) {
      const Contact c = surface.ContactAt(surface.RandomLocation(rng));
      // A closing direction uniform in the friction cone about the inward normal.
      const double cos_t = 1.0 - Uniform01(rng) * (1.0 - cone_cos_);
      const double phi = 2 * M_PI * Uniform01(rng);
      const Eigen::Vector3d n = -c.n_out;
      Eigen::Index least;
      n.cwiseAbs().minCoeff(&least);
      const Eigen::Vector3d e1 = n.cross(Eigen::Vector3d::Unit(least)).normalized();
      const Eigen::Vector3d e2 = n.cross(e1);
      const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
      const Eigen::Vector3d d = cos_t * n + sin_t * (std::cos(phi) * e1 + std::sin(phi) * e2);
      const auto pair = scene_.LineContacts(c.p, d);
      if (!pair) continue;
      // The opening only; the fingers' room is asked of the draws the planner keeps.
      const double width =
          (surface_.ContactAt(pair->first).p - surface_.ContactAt(pair->second).p).norm();
      if (width < scene_.options().min_width || width > scene_.options().max_width) continue;
      *grasp = {pair->first, pair->second};
      return true;
    }
    grasp->clear();
    return false;
  }

  bool draws_admitted() const override { return false; }

  bool Admits(const std::vector<SurfacePoint>& grasp, int finger,
              const SurfacePoint& candidate) const override {
    return finger == 0 ? Admitted(candidate, grasp[1]) : Admitted(grasp[0], candidate);
  }
  bool AdmitsGrasp(const std::vector<SurfacePoint>& grasp) const override {
    return Admitted(grasp[0], grasp[1]);
  }

  std::string Describe() const override {
    const JawOptions& o = scene_.options();
    return "a jaw opening " + FormatShortest(o.min_width) + " to " + FormatShortest(o.max_width) +
           " with room for its fingers";
  }

 private:
  bool Admitted(const SurfacePoint& a, const SurfacePoint& b) const {
    return scene_.Pose(surface_.ContactAt(a).p, surface_.ContactAt(b).p).has_value();
  }

  const JawScene& scene_;
  const GraspSurface& surface_;
  double cone_cos_;  // cos of the friction cone's half angle, atan(mu)
};

}  // namespace
}  // namespace internal

JawPlanResult PlanJawGrasp(const TriangleMesh& mesh, const GraspModel& model, const JawOptions& jaw,
                           const PlannerOptions& options) {
  std::string error;
  if (!model.IsValid(&error)) throw InputError(error);
  if (!std::isinf(options.max_span)) {
    throw InputError("max_span: a jaw's reach is its max_width");
  }
  if (options.fingertip_radius != 0.0) {
    throw InputError("fingertip_radius: a jaw's fingers are its boxes (finger_*, palm_*)");
  }
  PlannerOptions o = options;
  o.fingers = 2;
  const JawScene scene(mesh, jaw);
  const MeshSurface surface(mesh);
  const internal::JawRules rules(scene, surface, model.mu);
  JawPlanResult result;
  result.plan = internal::PlanWithRules<SurfacePoint>(surface, model, o, rules);
  if (!result.plan.contacts.empty()) {
    result.pose =
        scene.Pose(result.plan.contacts[0].Position(mesh), result.plan.contacts[1].Position(mesh));
    TRIGRASP_CHECK(result.pose.has_value(), "the jaw admitted a pair it has no pose for");
  }
  return result;
}

std::string JawPlanResult::BriefReport() const {
  std::string report = plan.BriefReport();
  if (pose) report += ", width " + FormatShortest(pose->width);
  return report;
}

}  // namespace trigrasp
