// The parallel-jaw planner (jaw.h): the cube's and the sphere's known answers, nothing when the
// jaw is too small, and on real meshes every pose checked against every triangle by a brute-force
// separating-axis test of its own (not CGAL's tree); a gripper mesh of the boxes colliding as the
// boxes do, in any frame its transform maps back.
#include <gtest/gtest.h>

#include <unistd.h>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "demo_meshes.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/planner/jaw.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp {
namespace {

TriangleMesh PaperMesh(const std::string& name) {
  return LoadMesh(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/" + name + ".off");
}

GraspModel SoftModel(const TriangleMesh& mesh) {
  GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  model.contact = ContactType::kSoft;
  model.torsion = 0.05 * model.torque_scale;
  return model;
}

// plan-jaw's defaults: the walk, then the polish.
PlannerOptions Small(std::uint64_t seed) {
  PlannerOptions o;
  o.K = 40;
  o.restarts = 4;
  o.seed = seed;
  o.threads = 1;
  o.polish = true;
  return o;
}

// --- An independent check of a pose: every triangle against the fingers' boxes. ---

// Whether the triangle (in the box's frame) meets the axis-aligned box |x| <= h about the
// origin: the 13 separating axes (Akenine-Moeller's test).
bool TriangleMeetsBox(const std::array<Eigen::Vector3d, 3>& v, const Eigen::Vector3d& h) {
  const std::array<Eigen::Vector3d, 3> e = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  auto separated = [&](const Eigen::Vector3d& axis) {
    if (axis.squaredNorm() < 1e-30) return false;
    const double p0 = v[0].dot(axis), p1 = v[1].dot(axis), p2 = v[2].dot(axis);
    const double r =
        h.x() * std::abs(axis.x()) + h.y() * std::abs(axis.y()) + h.z() * std::abs(axis.z());
    return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
  };
  for (int k = 0; k < 3; ++k) {
    if (separated(Eigen::Vector3d::Unit(k))) return false;
    for (int j = 0; j < 3; ++j) {
      if (separated(Eigen::Vector3d::Unit(k).cross(e[j]))) return false;
    }
  }
  return !separated(e[0].cross(e[1]));
}

// Whether the segment from p to q crosses the triangle (Moeller-Trumbore).
bool SegmentMeetsTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                          const std::array<Eigen::Vector3d, 3>& v) {
  const Eigen::Vector3d d = q - p, e1 = v[1] - v[0], e2 = v[2] - v[0];
  const Eigen::Vector3d h = d.cross(e2);
  const double a = e1.dot(h);
  if (std::abs(a) < 1e-18) return false;
  const Eigen::Vector3d s = p - v[0];
  const double u = s.dot(h) / a;
  const Eigen::Vector3d qv = s.cross(e1);
  const double w = d.dot(qv) / a, t = e2.dot(qv) / a;
  return u >= 0 && w >= 0 && u + w <= 1 && t >= 0 && t <= 1;
}

std::array<Eigen::Vector3d, 3> Corners(const TriangleMesh& mesh, int f) {
  return {mesh.vertices().row(mesh.faces()(f, 0)).transpose(),
          mesh.vertices().row(mesh.faces()(f, 1)).transpose(),
          mesh.vertices().row(mesh.faces()(f, 2)).transpose()};
}

// The jaw model of jaw.h, written out again: the pose's frame is orthonormal, right-handed, at
// the midpoint with x along the contacts; the lines of action are clear; no triangle meets a
// finger box (with its path in). Returns what failed, or "".
std::string CheckPose(const TriangleMesh& mesh, const JawOptions& o, const Eigen::Vector3d& a,
                      const Eigen::Vector3d& b, const JawPose& pose) {
  const Eigen::Matrix3d R = pose.pose.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = pose.pose.topRightCorner<3, 1>();
  if (!(R.transpose() * R).isIdentity(1e-9) || std::abs(R.determinant() - 1) > 1e-9)
    return "the frame is not a rotation";
  if ((t - (a + b) / 2).norm() > 1e-12) return "the origin is not the midpoint";
  const Eigen::Vector3d x = (b - a).normalized();
  if ((R.col(0) - x).norm() > 1e-9) return "x is not the closing axis";
  if ((R.col(2) - pose.approach).norm() > 1e-12) return "z is not the approach";
  if (std::abs(pose.width - (b - a).norm()) > 1e-12) return "width is not |b - a|";
  if (pose.width > o.max_width || pose.width < o.min_width) return "width out of range";
  const double size = (mesh.bbox_max() - mesh.bbox_min()).norm();
  const double reach = size;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto v = Corners(mesh, f);
    const double eps = 1e-6 * size;  // clear of the contacts' own faces
    if (o.max_width / 2 - pose.width / 2 > 2 * eps &&
        (SegmentMeetsTriangle(a - eps * x, t - o.max_width / 2 * x, v) ||
         SegmentMeetsTriangle(b + eps * x, t + o.max_width / 2 * x, v))) {
      return "a line of action crosses face " + std::to_string(f);
    }
    for (const double side : {-1.0, 1.0}) {
      const Eigen::Vector3d lo(side > 0 ? o.max_width / 2 : -(o.max_width / 2 + o.finger_thickness),
                               -o.finger_width / 2, -(o.finger_depth / 2 + reach));
      const Eigen::Vector3d hi(side > 0 ? o.max_width / 2 + o.finger_thickness : -o.max_width / 2,
                               o.finger_width / 2, o.finger_depth / 2);
      const Eigen::Vector3d centre = (lo + hi) / 2, half = (hi - lo) / 2;
      std::array<Eigen::Vector3d, 3> local;
      for (int k = 0; k < 3; ++k) local[k] = R.transpose() * (v[k] - t) - centre;
      if (TriangleMeetsBox(local, half)) {
        return "finger " + std::to_string(side > 0 ? 2 : 1) + " meets face " + std::to_string(f);
      }
    }
  }
  return "";
}

// --- The known answers. ---

// The 5 cm cube in an 8 cm jaw of fingers alone: contacts on opposite faces, 5 cm apart, in force
// closure with soft contacts, a pose with room.
TEST(Jaw, CubeIsHeldAcrossOppositeFaces) {
  const TriangleMesh mesh = PaperMesh("cube");
  JawOptions jaw;
  jaw.max_width = 0.08;
  jaw.palm_width = 0.0;
  const JawPlanResult r = PlanJawGrasp(mesh, SoftModel(mesh), jaw, Small(1));
  ASSERT_EQ(r.plan.contacts.size(), 2u) << r.plan.message;
  ASSERT_TRUE(r.pose.has_value());
  EXPECT_TRUE(r.plan.force_closure);
  const Eigen::Vector3d na = mesh.face_normals().row(r.plan.contacts[0].face);
  const Eigen::Vector3d nb = mesh.face_normals().row(r.plan.contacts[1].face);
  EXPECT_NEAR(na.dot(nb), -1.0, 1e-12);
  EXPECT_NEAR(r.pose->width, 0.05, 1e-6);
  const Eigen::Vector3d a = r.plan.contacts[0].Position(mesh),
                        b = r.plan.contacts[1].Position(mesh);
  EXPECT_EQ(CheckPose(mesh, jaw, a, b, *r.pose), "");
  EXPECT_NEAR(std::abs(r.pose->axis.dot(na)), 1.0, 1e-6);
  EXPECT_NEAR(r.pose->approach.dot(r.pose->axis), 0.0, 1e-12);
}

// A 4 cm jaw does not open around a 5 cm cube: nothing, said as such.
TEST(Jaw, TooSmallAJawFindsNothing) {
  const TriangleMesh mesh = PaperMesh("cube");
  JawOptions jaw;
  jaw.max_width = 0.04;
  const JawPlanResult r = PlanJawGrasp(mesh, SoftModel(mesh), jaw, Small(1));
  EXPECT_TRUE(r.plan.contacts.empty());
  EXPECT_FALSE(r.pose.has_value());
  EXPECT_FALSE(r.plan.force_closure);
  EXPECT_EQ(r.plan.termination, PlanTermination::kNoAdmissibleGrasp);
  EXPECT_EQ(r.plan.message,
            "none of the K = 40 random draws found a grasp with a jaw opening 0 to 0.04 with "
            "room for its fingers");
}

// The sphere is held across a diameter (its facets' inscribed radius is within 1% of its radius).
TEST(Jaw, SphereIsHeldAcrossADiameter) {
  const TriangleMesh mesh = PaperMesh("sphere");
  const double r_max = mesh.max_radius();
  JawOptions jaw;
  jaw.max_width = 3 * r_max;
  jaw.palm_width = 0.0;  // fingers alone: a palm would meet the sphere behind a diameter
  const JawPlanResult r = PlanJawGrasp(mesh, SoftModel(mesh), jaw, Small(2));
  ASSERT_TRUE(r.pose.has_value()) << r.plan.message;
  EXPECT_TRUE(r.plan.force_closure);
  EXPECT_LE(r.pose->width, 2 * r_max + 1e-12);
  EXPECT_GE(r.pose->width, 2 * r_max * 0.99);
  // Across the centre: the midpoint is the centre of mass to within the facets' depth.
  EXPECT_LT((r.pose->pose.topRightCorner<3, 1>() - mesh.center_of_mass()).norm(), 0.02 * r_max);
}

// Two hard point contacts resist no torque about the line through them: never force closure.
TEST(Jaw, HardContactsNeverClose) {
  const TriangleMesh mesh = PaperMesh("cube");
  JawOptions jaw;
  jaw.max_width = 0.08;
  const JawPlanResult r = PlanJawGrasp(mesh, MeshGraspModel(mesh, 0.5, 8), jaw, Small(1));
  ASSERT_TRUE(r.pose.has_value());
  EXPECT_FALSE(r.plan.force_closure);
  EXPECT_LE(r.plan.q, 1e-12);
}

TEST(Jaw, SameResultOnAnyThreads) {
  const TriangleMesh mesh = PaperMesh("joystick");
  JawOptions jaw;
  jaw.max_width = 0.08;
  PlannerOptions o = Small(5);
  const JawPlanResult one = PlanJawGrasp(mesh, SoftModel(mesh), jaw, o);
  o.threads = 2;
  const JawPlanResult two = PlanJawGrasp(mesh, SoftModel(mesh), jaw, o);
  EXPECT_EQ(one.plan.q, two.plan.q);
  EXPECT_EQ(one.plan.evaluations, two.plan.evaluations);
  ASSERT_EQ(one.pose.has_value(), two.pose.has_value());
  if (one.pose) {
    EXPECT_EQ(one.pose->pose, two.pose->pose);
  }
}

// The line through the cube's centre along x meets it at x = -0.025 and x = +0.025.
TEST(Jaw, LineContactsAreTheFirstAndLastHits) {
  const TriangleMesh mesh = PaperMesh("cube");
  JawOptions jaw;
  jaw.max_width = 0.08;
  jaw.palm_width = 0.0;  // fingers alone: a palm would meet the cube held across its middle
  const JawScene scene(mesh, jaw);
  const auto pair =
      scene.LineContacts(Eigen::Vector3d(0.3, 0.001, 0.002), Eigen::Vector3d::UnitX());
  ASSERT_TRUE(pair.has_value());
  EXPECT_NEAR(pair->first.Position(mesh).x(), -0.025, 1e-15);
  EXPECT_NEAR(pair->second.Position(mesh).x(), 0.025, 1e-15);
  EXPECT_FALSE(scene.LineContacts(Eigen::Vector3d(0, 1, 0), Eigen::Vector3d::UnitX()));
  // The opening range: a 5 cm pair is refused by a jaw that holds 6 cm and up.
  JawOptions narrow = jaw;
  narrow.min_width = 0.06;
  EXPECT_FALSE(JawScene(mesh, narrow)
                   .Pose(Eigen::Vector3d(-0.025, 0, 0), Eigen::Vector3d(0.025, 0, 0))
                   .has_value());
  EXPECT_TRUE(scene.Pose(Eigen::Vector3d(-0.025, 0, 0), Eigen::Vector3d(0.025, 0, 0)).has_value());
}

// Where the line through p along d crosses the triangle, as the parameter t of p + t d, or none
// (Moeller-Trumbore without the segment's bounds).
std::optional<double> LineCrossing(const Eigen::Vector3d& p, const Eigen::Vector3d& d,
                                   const std::array<Eigen::Vector3d, 3>& v) {
  const Eigen::Vector3d e1 = v[1] - v[0], e2 = v[2] - v[0];
  const Eigen::Vector3d h = d.cross(e2);
  const double a = e1.dot(h);
  if (std::abs(a) < 1e-18) return std::nullopt;
  const Eigen::Vector3d s = p - v[0];
  const double u = s.dot(h) / a;
  const Eigen::Vector3d q = s.cross(e1);
  const double w = d.dot(q) / a;
  if (u < 0 || w < 0 || u + w > 1) return std::nullopt;
  return e2.dot(q) / a;
}

// On the paper objects, lines from points inside faces in random directions: the contacts are
// where the line crosses the surface first and last, as every face crossed says.
TEST(Jaw, LineContactsAreTheExtremeCrossingsOfAllFaces) {
  for (const char* name : {"teapot", "joystick", "c_shape", "sphere", "cube"}) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = PaperMesh(name);
    JawOptions jaw;
    jaw.max_width = 0.08;
    const JawScene scene(mesh, jaw);
    std::srand(11);
    int crossed = 0;
    for (int i = 0; i < 300; ++i) {
      const int f = std::rand() % mesh.num_faces();
      const auto v = Corners(mesh, f);
      const double s = 0.1 + 0.8 * std::rand() / RAND_MAX, t = (0.9 - s) * std::rand() / RAND_MAX;
      const Eigen::Vector3d p = v[0] + s * (v[1] - v[0]) + t * (v[2] - v[0]);
      const Eigen::Vector3d d = Eigen::Vector3d::Random().normalized();
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (int g = 0; g < mesh.num_faces(); ++g) {
        if (const auto x = LineCrossing(p, d, Corners(mesh, g))) {
          lo = std::min(lo, *x);
          hi = std::max(hi, *x);
        }
      }
      const auto pair = scene.LineContacts(p, d);
      if (!(hi - lo > 1e-9)) {
        EXPECT_FALSE(pair.has_value()) << "line " << i;
        continue;
      }
      ++crossed;
      ASSERT_TRUE(pair.has_value()) << "line " << i;
      EXPECT_LT((pair->first.Position(mesh) - (p + lo * d)).norm(), 1e-12) << "line " << i;
      EXPECT_LT((pair->second.Position(mesh) - (p + hi * d)).norm(), 1e-12) << "line " << i;
    }
    EXPECT_GT(crossed, 200);
  }
}

// On the paper objects, poses near the surface: the fingers and the palm, with their path in,
// meet the mesh exactly when some triangle meets one of their boxes (the separating-axis test).
TEST(Jaw, FingersCollideWhenSomeTriangleMeetsABox) {
  for (const char* name : {"teapot", "joystick", "c_shape", "sphere", "cube"}) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = PaperMesh(name);
    JawOptions jaw;
    jaw.max_width = 0.08;
    const JawScene scene(mesh, jaw);
    std::srand(5);
    int colliding = 0, free = 0;
    for (int i = 0; i < 1000; ++i) {
      const int fa = std::rand() % mesh.num_faces();
      const Eigen::Vector3d a = mesh.vertices().row(mesh.faces()(fa, 0)).transpose();
      const Eigen::Vector3d b = a + 0.04 * Eigen::Vector3d::Random();
      if ((a - b).norm() < 1e-6) continue;
      const JawPose pose = scene.PoseAt(a, b, 2 * M_PI * (std::rand() % 360) / 360.0);
      const Eigen::Matrix3d R = pose.pose.topLeftCorner<3, 3>();
      const Eigen::Vector3d origin = pose.pose.topRightCorner<3, 1>();
      bool meets = false;
      for (const auto& [lo, hi] : scene.GripperBoxes()) {
        const Eigen::Vector3d centre = (lo + hi) / 2, half = (hi - lo) / 2;
        for (int f = 0; f < mesh.num_faces() && !meets; ++f) {
          std::array<Eigen::Vector3d, 3> local;
          const auto v = Corners(mesh, f);
          for (int k = 0; k < 3; ++k) local[k] = R.transpose() * (v[k] - origin) - centre;
          meets = TriangleMeetsBox(local, half);
        }
      }
      EXPECT_EQ(scene.FingersCollide(pose), meets) << "pose " << i;
      (meets ? colliding : free) += 1;
    }
    EXPECT_GT(colliding, 20);
    EXPECT_GT(free, 20);
  }
}

// The palm: behind the fingers, 2 cm behind the contacts (half of the 4 cm finger depth), it meets
// the 5 cm cube held across its middle from any side, but not held within 2 cm of a face it
// approaches through; without it, the fingers alone have room.
TEST(Jaw, ThePalmMeetsACubeHeldTooDeep) {
  const TriangleMesh mesh = PaperMesh("cube");  // [-0.025, 0.025]^3
  JawOptions jaw;
  jaw.max_width = 0.08;
  const JawScene scene(mesh, jaw);
  ASSERT_EQ(scene.GripperBoxes().size(), 3u);
  const Eigen::Vector3d a(-0.025, 0, 0), b(0.025, 0, 0);
  EXPECT_FALSE(scene.Pose(a, b).has_value());  // the middle: 2.5 cm of cube behind the contacts
  const Eigen::Vector3d up(0, 0, 0.01);        // 1.5 cm below the top face
  const JawPose from_above = scene.PoseAt(a + up, b + up, 0.0);
  ASSERT_NEAR(from_above.approach.z(), -1.0, 1e-12);  // towards the centre of mass
  EXPECT_FALSE(scene.FingersCollide(from_above));
  const Eigen::Vector3d down(0, 0, -0.01);  // the same pinch approached from above, too deep
  EXPECT_TRUE(scene.FingersCollide(scene.PoseAt(a + down, b + down, M_PI)));
  JawOptions fingers = jaw;
  fingers.palm_width = 0.0;
  const JawScene bare(mesh, fingers);
  EXPECT_EQ(bare.GripperBoxes().size(), 2u);
  EXPECT_TRUE(bare.Pose(a, b).has_value());
}

// The boxes of `o` at their own extent (no path in) as one closed mesh: 12 triangles each.
void BoxesAsMesh(const JawOptions& o, JawOptions* with_mesh) {
  const double x0 = o.max_width / 2, x1 = x0 + o.finger_thickness;
  const double half = std::max(o.palm_length / 2, x1), d = o.finger_depth / 2;
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes = {
      {{x0, -o.finger_width / 2, -d}, {x1, o.finger_width / 2, d}},
      {{-x1, -o.finger_width / 2, -d}, {-x0, o.finger_width / 2, d}},
      {{-half, -o.palm_width / 2, -d - o.palm_depth}, {half, o.palm_width / 2, -d}}};
  static constexpr int kQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                       {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  with_mesh->gripper_vertices.resize(8 * boxes.size(), 3);
  with_mesh->gripper_faces.resize(12 * boxes.size(), 3);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const auto& [lo, hi] = boxes[i];
    for (int k = 0; k < 8; ++k) {
      with_mesh->gripper_vertices.row(8 * i + k) << ((k & 1) ? hi.x() : lo.x()),
          ((k & 2) ? hi.y() : lo.y()), ((k & 4) ? hi.z() : lo.z());
    }
    for (int q = 0; q < 6; ++q) {
      const int* c = kQuads[q];
      with_mesh->gripper_faces.row(12 * i + 2 * q) << 8 * i + c[0], 8 * i + c[1], 8 * i + c[2];
      with_mesh->gripper_faces.row(12 * i + 2 * q + 1) << 8 * i + c[0], 8 * i + c[2], 8 * i + c[3];
    }
  }
}

TEST(Jaw, AGripperMeshOfTheBoxesCollidesAsTheBoxes) {
  for (const char* name : {"teapot", "joystick", "cube"}) {
    const TriangleMesh mesh = PaperMesh(name);
    JawOptions jaw;
    jaw.max_width = 0.08;
    JawOptions with_mesh = jaw;
    BoxesAsMesh(jaw, &with_mesh);
    // The same boxes moved and turned in the mesh's file, the transform taking them back.
    JawOptions moved = with_mesh;
    Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
    M.topLeftCorner<3, 3>() =
        Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() * 1000;
    M.topRightCorner<3, 1>() << 0.1, -0.2, 0.3;
    const Eigen::Matrix4d inverse = M.inverse();
    for (int v = 0; v < moved.gripper_vertices.rows(); ++v) {
      moved.gripper_vertices.row(v) =
          (inverse.topLeftCorner<3, 3>() * with_mesh.gripper_vertices.row(v).transpose() +
           inverse.topRightCorner<3, 1>())
              .transpose();
    }
    moved.gripper_transform = M;
    const JawScene boxes(mesh, jaw), gripper(mesh, with_mesh), back(mesh, moved);
    std::srand(7);
    int colliding = 0, free = 0;
    for (int i = 0; i < 1000; ++i) {
      // A point of the mesh and one up to 4 cm from it: the gripper near the surface.
      const int fa = std::rand() % mesh.num_faces();
      const Eigen::Vector3d a = mesh.vertices().row(mesh.faces()(fa, 0)).transpose();
      const Eigen::Vector3d b = a + 0.04 * Eigen::Vector3d::Random();
      if ((a - b).norm() < 1e-6) continue;
      const JawPose pose = boxes.PoseAt(a, b, 2 * M_PI * (std::rand() % 360) / 360.0);
      const bool expected = boxes.FingersCollide(pose);
      EXPECT_EQ(gripper.FingersCollide(pose), expected) << name << " pose " << i;
      EXPECT_EQ(back.FingersCollide(pose), expected) << name << " pose " << i;
      (expected ? colliding : free) += 1;
    }
    EXPECT_GT(colliding, 20) << name;
    EXPECT_GT(free, 20) << name;
  }
}

TEST(Jaw, AnObjectInsideTheGripperMeshCollides) {
  // A 1 cm cube whose every face misses the gripper: wholly inside the palm, or on its path in.
  TriangleMesh cube = PaperMesh("cube");  // [-0.025, 0.025]^3
  Eigen::MatrixX3d V = cube.vertices() * 0.2;
  const TriangleMesh small(V, cube.faces());
  JawOptions jaw;
  jaw.max_width = 0.08;
  BoxesAsMesh(jaw, &jaw);
  const JawScene scene(small, jaw);
  JawPose pose;  // the grasp frame at the origin of the mesh, turned about nothing
  for (const double z : {0.05, 0.09}) {  // inside the palm, and behind it on its path in
    pose.pose.topRightCorner<3, 1>() << 0, 0, z;
    EXPECT_TRUE(scene.FingersCollide(pose)) << z;
  }
  pose.pose.topRightCorner<3, 1>() << 0, 0, -0.05;  // the cube in front of the gripper
  EXPECT_FALSE(scene.FingersCollide(pose));
  pose.pose.topRightCorner<3, 1>() << 0, 0.2, 0.05;  // beside it
  EXPECT_FALSE(scene.FingersCollide(pose));
}

TEST(Jaw, BadOptionsAreRefusedByName) {
  const TriangleMesh mesh = PaperMesh("cube");
  const std::vector<std::pair<JawOptions, std::string>> cases = [] {
    std::vector<std::pair<JawOptions, std::string>> c;
    JawOptions o;
    c.push_back({o, "max_width must be finite and > 0, got 0"});
    o.max_width = 0.08;
    o.min_width = 0.1;
    c.push_back({o,
                 "min_width must be in [0, max_width = 0.080000000000000002], got "
                 "0.10000000000000001"});
    o.min_width = 0;
    o.finger_depth = -1;
    c.push_back({o, "finger_depth must be finite and > 0, got -1"});
    o.finger_depth = 0.04;
    o.approaches = 0;
    c.push_back({o, "approaches must be in [1, 360], got 0"});
    return c;
  }();
  for (const auto& [options, message] : cases) {
    try {
      PlanJawGrasp(mesh, SoftModel(mesh), options, Small(1));
      ADD_FAILURE() << "accepted: " << message;
    } catch (const InputError& e) {
      EXPECT_EQ(e.what(), message);
    }
  }
}

// --- Real meshes: CGAL's demo data (Debian's libcgal-demo), each pose checked by brute force. ---

using testing_meshes::DemoMeshDir;
using testing_meshes::kDemoMeshes;

// The paper's three non-convex objects in an 8 cm jaw: every pose checked triangle by triangle.
TEST(Jaw, EveryPoseOnThePaperObjectsHasRoomWhenCheckedTriangleByTriangle) {
  JawOptions jaw;
  jaw.max_width = 0.08;
  for (const char* name : {"joystick", "c_shape", "teapot"}) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = PaperMesh(name);
    for (const std::uint64_t seed : {1, 2, 3}) {
      const JawPlanResult r = PlanJawGrasp(mesh, SoftModel(mesh), jaw, Small(seed));
      ASSERT_TRUE(r.pose.has_value()) << r.plan.message;
      EXPECT_TRUE(r.plan.force_closure);
      EXPECT_EQ(CheckPose(mesh, jaw, r.plan.contacts[0].Position(mesh),
                          r.plan.contacts[1].Position(mesh), *r.pose),
                "")
          << "seed " << seed;
    }
  }
}

TEST(Jaw, EveryPoseOnRealMeshesHasRoomWhenCheckedTriangleByTriangle) {
  const std::string dir = DemoMeshDir();
  int found = 0;
  for (const char* name : kDemoMeshes) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = LoadMesh(dir + "/data/meshes/" + name + ".off");
    const double size = (mesh.bbox_max() - mesh.bbox_min()).norm();
    JawOptions jaw;  // a gripper to the object's scale
    jaw.max_width = 0.5 * size;
    jaw.finger_depth = 0.1 * size;
    jaw.finger_width = 0.05 * size;
    jaw.finger_thickness = 0.03 * size;
    for (const std::uint64_t seed : {1, 2}) {
      const JawPlanResult r = PlanJawGrasp(mesh, SoftModel(mesh), jaw, Small(seed));
      if (!r.pose) continue;
      ++found;
      const Eigen::Vector3d a = r.plan.contacts[0].Position(mesh);
      const Eigen::Vector3d b = r.plan.contacts[1].Position(mesh);
      EXPECT_EQ(CheckPose(mesh, jaw, a, b, *r.pose), "") << "seed " << seed;
    }
  }
  EXPECT_GE(found, 8);  // the check ran on poses, not on nothing
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace trigrasp
