// Patches of the smooth baseline: parsing, the analytic point and normal, domains, and the Ceres
// closest-point projection.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "smooth_ipopt/patch.h"
#include "smooth_ipopt/project.h"
#include "smooth_test_shapes.h"
#include "trigrasp/error.h"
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
  const Patch& plane = MixedPatches().ById(1);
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

}  // namespace
}  // namespace trigrasp::smooth
