// Patches of the smooth baseline: parsing, the analytic point and normal, domains, and the Ceres
// closest-point projection.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>

#include "smooth_ipopt/patch.h"
#include "smooth_ipopt/project.h"
#include "smooth_test_shapes.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/random.h"

namespace trigrasp::smooth {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kPi = 3.14159265358979323846;

PatchSet MixedPatches() {
  // One patch of each kind; the Bezier patch is a curved sheet over [0, 1]^2 lifted by z.
  nlohmann::json control = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const double x = i / 3.0, y = j / 3.0;
      control.push_back({x, y, 0.3 * std::sin(2.0 * x) * std::cos(1.5 * y) + 0.1 * x * y});
    }
  }
  const nlohmann::json j = {
      {"object", "mixed"},
      {"patches",
       {{{"id", 1},
         {"kind", "plane"},
         {"point", {0, 0, 2}},
         {"normal", {0, 0, 1}},
         {"polygon", {{0, 0, 2}, {2, 0, 2}, {2, 1, 2}, {1, 1, 2}, {1, 2, 2}, {0, 2, 2}}}},
        {{"id", 2},
         {"kind", "cylinder"},
         {"axis_point", {0.1, 0.2, 0.3}},
         {"axis_direction", {0, 1, 1}},
         {"radius", 0.4},
         {"height_range", {-0.5, 0.7}}},
        {{"id", 3}, {"kind", "sphere"}, {"center", {1, -1, 0.5}}, {"radius", 0.8}},
        {{"id", 4}, {"kind", "bezier"}, {"control_points", control}, {"orientation", 1}}}}};
  return ParsePatches(j.dump(), "mixed.patches.json");
}

TEST(ParsePatches, ReadsEveryKindAndFacePatch) {
  const PatchSet set = ParsePatches(testing::CubePatchesJson(), "cube.patches.json");
  EXPECT_EQ(set.object, "cube");
  ASSERT_EQ(set.patches.size(), 6u);
  EXPECT_EQ(set.face_patch.size(), 12u);
  for (const Patch& p : set.patches) {
    EXPECT_TRUE(p.convex);
    EXPECT_EQ(p.constraints.size(), 4u);
    // The frame is right-handed around the outward normal, so the polygon is ccw in (u, v).
    EXPECT_NEAR(p.t1.cross(p.t2).dot(p.normal), 1.0, 1e-12);
  }
  const PatchSet mixed = MixedPatches();
  EXPECT_FALSE(mixed.ById(1).convex);  // the L-shaped polygon
  EXPECT_TRUE(mixed.ById(1).constraints.empty());
  EXPECT_EQ(mixed.ById(4).kind, PatchKind::kBezier);
}

TEST(ParsePatches, RejectsBadFilesWithOneClearMessage) {
  EXPECT_THAT([] { LoadPatches("/nonexistent/x.patches.json"); },
              ThrowsMessage<InputError>(HasSubstr("/nonexistent/x.patches.json: cannot open")));
  EXPECT_THAT([] { ParsePatches("{not json", "f.json"); },
              ThrowsMessage<InputError>(HasSubstr("f.json: not valid JSON")));
  EXPECT_THAT([] { ParsePatches(R"({"patches":[{"id":0,"kind":"torus"}]})", "f.json"); },
              ThrowsMessage<InputError>(HasSubstr("unknown kind 'torus'")));
  EXPECT_THAT(
      [] {
        ParsePatches(R"({"patches":[{"id":0,"kind":"sphere","center":[0,0,0],"radius":-1}]})",
                     "f.json");
      },
      ThrowsMessage<InputError>(HasSubstr("radius must be positive")));
  EXPECT_THAT(
      [] {
        ParsePatches(
            R"({"patches":[{"id":0,"kind":"sphere","center":[0,0,0],"radius":1}],"face_patch":[0,5]})",
            "f.json");
      },
      ThrowsMessage<InputError>(HasSubstr("unknown patch 5")));
  EXPECT_EQ(DefaultPatchPath("datasets/meshes/cube.off"), "datasets/meshes/cube.patches.json");
}

TEST(Patch, NormalIsUnitAndOrthogonalToTheSurface) {
  const PatchSet set = MixedPatches();
  Rng rng = StreamRng(7, 0);
  for (const Patch& patch : set.patches) {
    for (int s = 0; s < 20; ++s) {
      const Eigen::Vector2d uv = patch.Sample(rng);
      ASSERT_TRUE(patch.Contains(uv)) << PatchKindName(patch.kind);
      const Eigen::Vector3d n = patch.Normal(uv);
      EXPECT_NEAR(n.norm(), 1.0, 1e-12);
      // Orthogonal to both parameter derivatives (central differences).
      for (int k = 0; k < 2; ++k) {
        Eigen::Vector2d h = Eigen::Vector2d::Zero();
        h[k] = 1e-6;
        const Eigen::Vector3d d = (patch.Point(uv + h) - patch.Point(uv - h)) / 2e-6;
        EXPECT_NEAR(n.dot(d), 0.0, 1e-6 * (1.0 + d.norm())) << PatchKindName(patch.kind);
      }
    }
  }
  // Outward: the sphere's normal points away from its centre, the cylinder's from its axis.
  const Patch& sphere = set.ById(3);
  const Eigen::Vector2d uv(1.0, 2.0);
  EXPECT_GT((sphere.Point(uv) - sphere.center).dot(sphere.Normal(uv)), 0.79);
}

TEST(Patch, ClampKeepsANonConvexPolygonsPointsInside) {
  const PatchSet set = MixedPatches();
  const Patch& plane = set.ById(1);
  // (1.5, 1.5) is in the bounding box but in the L's notch: clamped to the notch's border.
  const Eigen::Vector2d q = plane.Clamp(Eigen::Vector2d(1.5, 1.4));
  EXPECT_TRUE(plane.Contains(q));
  EXPECT_FALSE(plane.Contains(Eigen::Vector2d(1.5, 1.4)));
  EXPECT_NEAR((q - Eigen::Vector2d(1.5, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(plane.Clamp(Eigen::Vector2d(0.5, 1.5)), Eigen::Vector2d(0.5, 1.5));
}

TEST(ProjectToPatch, PointsOnEveryPatchKindRoundTrip) {
  const PatchSet set = MixedPatches();
  Rng rng = StreamRng(11, 0);
  for (const Patch& patch : set.patches) {
    for (int s = 0; s < 25; ++s) {
      const Eigen::Vector2d uv = patch.Sample(rng);
      const Eigen::Vector3d p = patch.Point(uv);
      const Projection pr = ProjectToPatch(patch, p);
      EXPECT_LT(pr.distance, 1e-9) << PatchKindName(patch.kind) << " uv " << uv.transpose();
      EXPECT_LT((patch.Point(pr.uv) - p).norm(), 1e-9);
      EXPECT_TRUE(patch.Contains(pr.uv));
      // And back: projecting the found point gives the same parameters' point again.
      EXPECT_LT((patch.Point(ProjectToPatch(patch, pr.p).uv) - p).norm(), 1e-9);
    }
  }
}

TEST(ProjectToPatch, OffSurfacePointsGoToTheNearestPoint) {
  const PatchSet set = MixedPatches();
  const Patch& sphere = set.ById(3);
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 2, -0.5).normalized();
  const Projection pr = ProjectToPatch(sphere, sphere.center + 2.0 * dir);
  EXPECT_NEAR(pr.distance, 2.0 - 0.8, 1e-9);
  EXPECT_LT((pr.p - (sphere.center + 0.8 * dir)).norm(), 1e-9);
  // The cylinder: a point beyond the top of its height range lands on the top rim.
  const Patch& cylinder = set.ById(2);
  const Eigen::Vector3d q = cylinder.axis_point + 1.2 * cylinder.axis_direction + 0.9 * cylinder.e2;
  const Projection pc = ProjectToPatch(cylinder, q);
  EXPECT_NEAR(pc.uv[1], 0.7, 1e-9);
  EXPECT_NEAR(std::remainder(pc.uv[0] - 0.5 * kPi, 2.0 * kPi), 0.0, 1e-9);
  // The Bezier patch: Ceres' answer is a stationary point (residual orthogonal to the surface).
  const Patch& bezier = set.ById(4);
  const Eigen::Vector2d uv(0.37, 0.61);
  const Eigen::Vector3d off = bezier.Point(uv) + 0.05 * bezier.Normal(uv);
  const Projection pb = ProjectToPatch(bezier, off);
  EXPECT_LT((pb.uv - uv).norm(), 1e-7);
  EXPECT_NEAR(pb.distance, 0.05, 1e-9);
}

// The nearest point of the parameter box on a fine grid: an upper bound on the least distance
// that depends on no closed form and no local search.
double GridDistance(const Patch& patch, const Eigen::Vector3d& q) {
  constexpr int kSteps = 200;
  Eigen::Vector2d lo = patch.lower, hi = patch.upper;
  for (int k = 0; k < 2; ++k) {
    if (!std::isfinite(lo[k])) {
      lo[k] = -kPi;
      hi[k] = kPi;
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kSteps; ++i) {
    for (int j = 0; j <= kSteps; ++j) {
      const Eigen::Vector2d uv(lo[0] + (hi[0] - lo[0]) * i / kSteps,
                               lo[1] + (hi[1] - lo[1]) * j / kSteps);
      best = std::min(best, (patch.Point(patch.Clamp(uv)) - q).norm());
    }
  }
  return best;
}

// Plane, cylinder and sphere patches are projected in closed form: the same nearest point as
// Ceres' iterative projection, and no farther than any point of a fine grid of the domain (so
// the global nearest point, also where the domain cuts the patch: angle and polar ranges, a
// non-convex polygon, a hole).
TEST(ProjectToPatch, ClosedFormsAgreeWithCeresOnEveryAnalyticKind) {
  const PatchSet set = ParsePatches(
      R"({"patches":[
        {"id":0,"kind":"plane","point":[0,0,2],"normal":[0,0,1],
         "polygon":[[0,0,2],[2,0,2],[2,1,2],[1,1,2],[1,2,2],[0,2,2]]},
        {"id":1,"kind":"plane","point":[0,0,1],"normal":[0,0.6,0.8],
         "polygon":[[-1,-0.8,1.6],[1,-0.8,1.6],[1,0.8,0.4],[-1,0.8,0.4]],
         "holes":[{"kind":"circle","center":[0.2,0,1],"radius":0.5}]},
        {"id":2,"kind":"cylinder","axis_point":[0.1,0.2,0.3],"axis_direction":[0,1,1],
         "radius":0.4,"height_range":[-0.5,0.7]},
        {"id":3,"kind":"cylinder","axis_point":[0,0,0],"axis_direction":[0,0,1],"radius":1,
         "height_range":[0,1],"angle_range":[0.5,2.5]},
        {"id":4,"kind":"sphere","center":[1,-1,0.5],"radius":0.8},
        {"id":5,"kind":"sphere","center":[0,0,0.14],"radius":0.03,"polar_range":[0,2.29]},
        {"id":6,"kind":"sphere","center":[0,0,0],"radius":1,"polar_range":[0.4,1.9],
         "azimuth_range":[-1,1.2]}]})",
      "analytic.json");
  Rng rng = StreamRng(23, 0);
  for (const Patch& patch : set.patches) {
    SCOPED_TRACE(std::string(PatchKindName(patch.kind)) + " " + std::to_string(patch.id));
    // A sphere cut in both angles: from the clamped guess Ceres' trust region can stop on the
    // domain's border short of the nearest point, so there the closed form is only required to
    // be no farther (and the grid bound above makes it the nearest).
    const bool sector = patch.kind == PatchKind::kSphere && std::isfinite(patch.lower[1]);
    const Eigen::Vector3d middle = patch.Point(patch.Sample(rng));
    const double size = (patch.Point(patch.Sample(rng)) - middle).norm() + patch.radius + 0.1;
    for (int s = 0; s < 40; ++s) {
      // Points near the patch, on it and off it, inside and outside its ranges.
      const Eigen::Vector3d q =
          middle +
          2.0 * size *
              Eigen::Vector3d(Uniform01(rng) - 0.5, Uniform01(rng) - 0.5, Uniform01(rng) - 0.5);
      const Projection closed = ProjectToPatch(patch, q);
      const Projection ceres = ProjectToPatchWithCeres(patch, q);
      EXPECT_EQ(closed.iterations, 0);
      EXPECT_TRUE(closed.converged);
      EXPECT_TRUE(patch.Contains(closed.uv)) << closed.uv.transpose();
      EXPECT_NEAR(closed.distance, (patch.Point(closed.uv) - q).norm(), 1e-15);
      EXPECT_LE(closed.distance, GridDistance(patch, q) + 1e-12) << "q " << q.transpose();
      if (sector) {
        EXPECT_LE(closed.distance, ceres.distance + 1e-12) << "q " << q.transpose();
        continue;
      }
      EXPECT_NEAR(closed.distance, ceres.distance, 1e-10) << "q " << q.transpose();
      EXPECT_LT((closed.p - ceres.p).norm(), 1e-7) << "q " << q.transpose();
    }
  }
}

TEST(ProjectToPatch, MeshVerticesLieOnTheirFacesPatches) {
  for (const bool cube : {true, false}) {
    const PatchSet set =
        ParsePatches(cube ? testing::CubePatchesJson() : testing::SpherePatchesJson(), "t");
    const TriangleMesh mesh = cube ? testing::CubeMesh() : testing::OctahedronMesh();
    for (int f = 0; f < mesh.num_faces(); ++f) {
      const Patch& patch = set.ById(mesh.patch_ids()[f]);
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d v = mesh.vertices().row(mesh.faces()(f, k)).transpose();
        const Projection pr = ProjectToPatch(patch, v);
        EXPECT_LT(pr.distance, 1e-9);
        EXPECT_LT((patch.Point(pr.uv) - v).norm(), 1e-9);
        EXPECT_TRUE(patch.Contains(pr.uv));
        // The patch's normal there agrees with the face's outward normal in sign.
        EXPECT_GT(patch.Normal(pr.uv).dot(mesh.face_normals().row(f).transpose()), 0.5);
      }
    }
  }
}

TEST(Patch, AHoleIsCutOutOfAPlanesDomain) {
  const PatchSet set = ParsePatches(
      R"({"patches":[{"id":0,"kind":"plane","point":[0,0,1],"normal":[0,0,1],
          "polygon":[[-1,-1,1],[1,-1,1],[1,1,1],[-1,1,1]],
          "holes":[{"kind":"circle","center":[0.2,0,1],"radius":0.3}]}]})",
      "hole.json");
  const Patch& plane = set.ById(0);
  ASSERT_EQ(plane.holes.size(), 1u);
  // The frame's first axis follows the first polygon edge (+x), so (u, v) = (x, y) here.
  EXPECT_NEAR((plane.holes[0].center - Eigen::Vector2d(0.2, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(plane.Contains(Eigen::Vector2d(0.3, 0.1)));
  EXPECT_TRUE(plane.Contains(Eigen::Vector2d(0.6, 0.1)));
  // Inside the hole: out radially to the rim.
  EXPECT_NEAR((plane.Clamp(Eigen::Vector2d(0.3, 0.0)) - Eigen::Vector2d(0.5, 0.0)).norm(), 0.0,
              1e-12);
  Rng rng = StreamRng(3, 0);
  for (int s = 0; s < 200; ++s) {
    EXPECT_GE((plane.Sample(rng) - plane.holes[0].center).norm(), 0.3);
  }
  EXPECT_THAT(
      [] {
        ParsePatches(R"({"patches":[{"id":0,"kind":"plane","point":[0,0,0],"normal":[0,0,1],
            "polygon":[[0,0,0],[1,0,0],[0,1,0]],"holes":[{"kind":"square"}]}]})",
                     "h.json");
      },
      ThrowsMessage<InputError>(HasSubstr("h.json: patch 0 hole: only")));
}

TEST(Patch, AFullTurnAngleRangeIsPeriodic) {
  const PatchSet set = ParsePatches(
      R"({"patches":[
        {"id":0,"kind":"cylinder","axis_point":[0,0,0],"axis_direction":[0,0,1],"radius":1,
         "height_range":[0,1],"angle_range":[0,6.283185307179586]},
        {"id":1,"kind":"cylinder","axis_point":[0,0,0],"axis_direction":[0,0,1],"radius":1,
         "height_range":[0,1],"angle_range":[0,1.5]},
        {"id":2,"kind":"sphere","center":[0,0,0],"radius":1,"polar_range":[0,2],
         "azimuth_range":[0,6.283185307179586]},
        {"id":3,"kind":"sphere","center":[0,0,0],"radius":1,"azimuth_range":[-1,1]}]})",
      "turn.json");
  EXPECT_FALSE(std::isfinite(set.ById(0).lower[0]));  // a seam at 0 would block a contact
  EXPECT_FALSE(std::isfinite(set.ById(0).upper[0]));
  EXPECT_EQ(set.ById(1).lower[0], 0.0);
  EXPECT_EQ(set.ById(1).upper[0], 1.5);
  EXPECT_FALSE(std::isfinite(set.ById(2).lower[1]));
  EXPECT_EQ(set.ById(2).upper[0], 2.0);
  EXPECT_EQ(set.ById(3).lower[1], -1.0);
  EXPECT_EQ(set.ById(3).upper[1], 1.0);
  EXPECT_FALSE(set.ById(3).Contains(Eigen::Vector2d(1.0, 1.5)));
  // A point at azimuth -0.5 projects into the bounded range, not to 2 pi - 0.5.
  const Projection pr =
      ProjectToPatch(set.ById(3), Eigen::Vector3d(std::cos(-0.5), std::sin(-0.5), 0.0));
  EXPECT_NEAR(pr.uv[1], -0.5, 1e-9);
  EXPECT_LT(pr.distance, 1e-9);
}

// The generated datasets (datasets/meshes): the generator's conventions are the ones of Patch,
// and every vertex of every face projects onto the face's patch within 1e-9.
TEST(ProjectToPatch, DatasetMeshVerticesLieOnTheirFacesPatches) {
  const std::string dir = std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/";
  for (const std::string name : {"joystick", "c_shape", "teapot", "cube", "sphere"}) {
    SCOPED_TRACE(name);
    const PatchSet set = LoadPatches(dir + name + ".patches.json");
    const TriangleMesh mesh = LoadMesh(dir + name + ".off", set.face_patch);
    ASSERT_EQ(static_cast<int>(mesh.patch_ids().size()), mesh.num_faces());
    double worst = 0.0, weighted_agreement = 0.0, total_area = 0.0;
    int checked = 0;
    for (int f = 0; f < mesh.num_faces(); ++f) {
      const Patch& patch = set.ById(mesh.patch_ids()[f]);
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d v = mesh.vertices().row(mesh.faces()(f, k)).transpose();
        const Projection pr = ProjectToPatch(patch, v);
        worst = std::max(worst, pr.distance);
        ++checked;
        ASSERT_LT(pr.distance, 1e-9) << "face " << f << " vertex " << k << " patch " << patch.id
                                     << " (" << PatchKindName(patch.kind) << ")";
        ASSERT_TRUE(patch.Contains(pr.uv)) << "face " << f << " uv " << pr.uv.transpose();
        ASSERT_LT((patch.Point(pr.uv) - v).norm(), 1e-9);
        // And back: the found point projects to itself.
        ASSERT_LT((patch.Point(ProjectToPatch(patch, pr.p).uv) - v).norm(), 1e-9);
      }
      // The patch's normal at the face's centroid agrees with the face's outward normal (a
      // flipped convention, e.g. a polar angle from -z or an inward Bezier, would turn the
      // area-weighted mean negative). Only the teapot's coarse facets may differ much: slivers
      // at the spout's tip and the handle's tight curve.
      const Eigen::Vector3d centroid =
          (mesh.vertices().row(mesh.faces()(f, 0)) + mesh.vertices().row(mesh.faces()(f, 1)) +
           mesh.vertices().row(mesh.faces()(f, 2)))
              .transpose() /
          3.0;
      const Eigen::Vector3d n = patch.Normal(ProjectToPatch(patch, centroid).uv);
      const double agreement = n.dot(mesh.face_normals().row(f).transpose());
      const double area = mesh.face_areas()[f];
      weighted_agreement += area * agreement;
      total_area += area;
      if (patch.kind != PatchKind::kBezier) {
        ASSERT_GT(agreement, 0.9) << "face " << f;
      }
    }
    EXPECT_EQ(checked, 3 * mesh.num_faces());
    EXPECT_GT(weighted_agreement / total_area, 0.98);
    RecordProperty(name + "_worst_distance", std::to_string(worst));
  }
  // The joystick's stick: angle 0 is +x ("angle_zero": [1, 0, 0]), heights along the axis from
  // axis_point; the knob's polar angle is from +z and stops where the stick enters it.
  const PatchSet joystick = LoadPatches(dir + "joystick.patches.json");
  const Patch& stick = joystick.ById(6);
  ASSERT_EQ(stick.kind, PatchKind::kCylinder);
  EXPECT_FALSE(std::isfinite(stick.lower[0]));  // "angle_range": [0, 2 pi] is the full turn
  const Eigen::Vector3d at0 = stick.Point(Eigen::Vector2d(0.0, stick.lower[1]));
  EXPECT_NEAR(at0.x(), stick.radius, 1e-12);
  EXPECT_NEAR(at0.y(), 0.0, 1e-12);
  EXPECT_NEAR(at0.z(), stick.axis_point.z() + stick.lower[1], 1e-12);
  EXPECT_GT(stick.Point(Eigen::Vector2d(0.5 * kPi, 0.0)).y(), 0.99 * stick.radius);
  const Patch& knob = joystick.ById(7);
  ASSERT_EQ(knob.kind, PatchKind::kSphere);
  EXPECT_NEAR(knob.Point(Eigen::Vector2d(0.0, 0.0)).z(), knob.center.z() + knob.radius, 1e-12);
  // The knob's lowest point meets the stick's top rim.
  const Eigen::Vector3d rim = knob.Point(Eigen::Vector2d(knob.upper[0], 0.0));
  EXPECT_NEAR(std::hypot(rim.x(), rim.y()), stick.radius, 1e-9);
  EXPECT_NEAR(rim.z(), stick.axis_point.z() + stick.upper[1], 1e-9);
  // The base's top has the stick's footprint cut out.
  const Patch& top = joystick.ById(5);
  ASSERT_EQ(top.holes.size(), 1u);
  EXPECT_NEAR(top.holes[0].radius, stick.radius, 1e-12);
}

}  // namespace
}  // namespace trigrasp::smooth
