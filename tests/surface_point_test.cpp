#include "trigrasp/mesh/surface_point.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "trigrasp/error.h"

namespace trigrasp {
namespace {

using ::testing::ThrowsMessage;

// A square [0,1]^2 of two faces, with a third face attached to face 0's edge 0, so that face 0
// has one neighbour across each of edges 0 and 1 and a boundary edge 2:
//   face 0 = (0, 1, 2): edge 0 = 0-1 (face 2 below), edge 1 = 1-2 (face 1), edge 2 = 2-0 (open).
TriangleMesh Strip() {
  Eigen::MatrixX3d V(5, 3);
  V << 0, 0, 0,    // 0
      1, 0, 0,     // 1
      0, 1, 0,     // 2
      1, 1, 0,     // 3
      0.5, -1, 0;  // 4
  Eigen::MatrixX3i F(3, 3);
  F << 0, 1, 2, 1, 3, 2, 1, 0, 4;
  return TriangleMesh(V, F);
}

SurfacePoint Point(int face, double a1, double a2) {
  SurfacePoint p;
  p.face = face;
  p.alpha1 = a1;
  p.alpha2 = a2;
  return p;
}

TEST(SurfacePoint, DefaultIsUnset) {
  const SurfacePoint p;
  EXPECT_EQ(p.face, kNoFace);
  EXPECT_TRUE(std::isnan(p.alpha1));
  EXPECT_TRUE(std::isnan(p.alpha2));
  EXPECT_THROW(p.Validate(Strip()), InputError);
}

TEST(SurfacePoint, ValidateNamesTheOffendingValue) {
  const TriangleMesh mesh = Strip();
  EXPECT_NO_THROW(Point(0, 0.5, 0.5).Validate(mesh));
  EXPECT_NO_THROW(Point(0, -0.5e-4, 1.0).Validate(mesh));
  EXPECT_THAT([&] { Point(3, 0.1, 0.1).Validate(mesh); },
              ThrowsMessage<InputError>("surface point: face 3 out of range (3 faces)"));
  EXPECT_THAT([&] { Point(1, -0.25, 0.1).Validate(mesh); },
              ThrowsMessage<InputError>("surface point on face 1: alpha1 = -0.25 is below -1e-4"));
  EXPECT_THAT([&] { Point(1, 0.1, -0.5).Validate(mesh); },
              ThrowsMessage<InputError>("surface point on face 1: alpha2 = -0.5 is below -1e-4"));
  EXPECT_THAT([&] { Point(1, 0.75, 0.5).Validate(mesh); },
              ThrowsMessage<InputError>(
                  "surface point on face 1: alpha1 + alpha2 = 1.25 exceeds 1 + 1e-4"));
}

TEST(SurfacePoint, PositionFollowsTheDefinitionWithV1) {
  const TriangleMesh mesh = Strip();
  // Face 1 = (1, 3, 2): p = v1 + a1 (v2 - v1) + a2 (v3 - v1).
  EXPECT_TRUE(Point(1, 0, 0).Position(mesh).isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(Point(1, 1, 0).Position(mesh).isApprox(Eigen::Vector3d(1, 1, 0)));
  EXPECT_TRUE(Point(1, 0, 1).Position(mesh).isApprox(Eigen::Vector3d(0, 1, 0)));
  EXPECT_TRUE(Point(1, 0.25, 0.5).Position(mesh).isApprox(Eigen::Vector3d(0.5, 0.75, 0)));
}

TEST(ProjectToFace, RecoversCoordinatesOfPointsInTheFace) {
  const TriangleMesh mesh = Strip();
  Rng rng(7);
  for (int i = 0; i < 200; ++i) {
    const int f = i % 3;
    double a1 = Uniform01(rng), a2 = Uniform01(rng);
    if (a1 + a2 > 1) a1 = 1 - a1, a2 = 1 - a2;
    const Eigen::Vector3d lift = 0.3 * mesh.face_normals().row(f).transpose();
    const SurfacePoint q = ProjectToFace(mesh, f, Point(f, a1, a2).Position(mesh) + lift);
    EXPECT_EQ(q.face, f);
    EXPECT_NEAR(q.alpha1, a1, 1e-12);
    EXPECT_NEAR(q.alpha2, a2, 1e-12);
  }
}

TEST(ProjectToFace, ClampsOutsidePointsToTheNearestPointOfTheTriangle) {
  const TriangleMesh mesh = Strip();
  // Face 0 = (0,0,0), (1,0,0), (0,1,0).
  SurfacePoint q = ProjectToFace(mesh, 0, {-1, -1, 2});
  EXPECT_EQ(q.alpha1, 0.0);
  EXPECT_EQ(q.alpha2, 0.0);
  q = ProjectToFace(mesh, 0, {1, 1, 0});  // nearest: middle of the hypotenuse
  EXPECT_NEAR(q.alpha1, 0.5, 1e-15);
  EXPECT_NEAR(q.alpha2, 0.5, 1e-15);
  q = ProjectToFace(mesh, 0, {0.25, -3, 0});  // nearest: on edge 0
  EXPECT_NEAR(q.alpha1, 0.25, 1e-15);
  EXPECT_EQ(q.alpha2, 0.0);
  q = ProjectToFace(mesh, 0, {3, -1, 0});  // nearest: vertex 1
  EXPECT_EQ(q.alpha1, 1.0);
  EXPECT_EQ(q.alpha2, 0.0);
  EXPECT_THROW(ProjectToFace(mesh, 5, {0, 0, 0}), InputError);
}

TEST(StepInFace, StaysInsideAndDoesNotDraw) {
  const TriangleMesh mesh = Strip();
  Rng rng(1), untouched(1);
  const FaceStep step = StepInFace(mesh, Point(0, 0.2, 0.2), 0.1, 0.3, rng);
  EXPECT_EQ(step.kind, FaceStep::Kind::kInside);
  EXPECT_EQ(step.point.face, 0);
  EXPECT_DOUBLE_EQ(step.point.alpha1, 0.3);
  EXPECT_DOUBLE_EQ(step.point.alpha2, 0.5);
  EXPECT_EQ(rng(), untouched());
}

TEST(StepInFace, TargetOnTheBoundaryIsInside) {
  const TriangleMesh mesh = Strip();
  Rng rng(1);
  EXPECT_EQ(StepInFace(mesh, Point(0, 0.2, 0.2), 0.3, 0.3, rng).kind, FaceStep::Kind::kInside);
  EXPECT_EQ(StepInFace(mesh, Point(0, 0.2, 0.2), -0.2, -0.2, rng).kind, FaceStep::Kind::kInside);
  EXPECT_EQ(StepInFace(mesh, Point(0, 0.2, 0.2), 0.0, -0.2, rng).kind, FaceStep::Kind::kInside);
}

TEST(StepInFace, CrossesToNeighbourOfSharedEdge) {
  const TriangleMesh mesh = Strip();
  Rng rng(3), untouched(3);
  // Through edge 0 (alpha2 = 0) into face 2.
  FaceStep s = StepInFace(mesh, Point(0, 0.3, 0.2), 0.1, -0.5, rng);
  EXPECT_EQ(s.kind, FaceStep::Kind::kCrossed);
  EXPECT_EQ(s.edge, 0);
  EXPECT_EQ(s.next_face, 2);
  EXPECT_FALSE(s.through_vertex);
  // Through edge 1 (alpha1 + alpha2 = 1) into face 1.
  s = StepInFace(mesh, Point(0, 0.3, 0.2), 0.6, 0.4, rng);
  EXPECT_EQ(s.kind, FaceStep::Kind::kCrossed);
  EXPECT_EQ(s.edge, 1);
  EXPECT_EQ(s.next_face, 1);
  // The neighbour across the reported edge shares it.
  EXPECT_EQ(mesh.neighbours()(1, 2), 0);
  EXPECT_EQ(rng(), untouched());
}

TEST(StepInFace, ReportsABoundaryEdge) {
  const TriangleMesh mesh = Strip();
  Rng rng(3);
  const FaceStep s = StepInFace(mesh, Point(0, 0.3, 0.2), -0.8, 0.1, rng);
  EXPECT_EQ(s.kind, FaceStep::Kind::kBoundary);
  EXPECT_EQ(s.edge, 2);
  EXPECT_EQ(s.next_face, kNoFace);
}

TEST(StepInFace, TheFirstViolatedConstraintWins) {
  const TriangleMesh mesh = Strip();
  Rng rng(3);
  // Target (-0.1, -2): violates alpha1 >= 0 (t = 0.5) and alpha2 >= 0 (t = 0.09): edge 0 first.
  FaceStep s = StepInFace(mesh, Point(0, 0.1, 0.2), -0.2, -2.2, rng);
  EXPECT_EQ(s.edge, 0);
  // Target (-2, -0.1) from (0.2, 0.1): alpha1 = 0 at t = 0.0909, alpha2 = 0 at t = 0.5: edge 2.
  s = StepInFace(mesh, Point(0, 0.2, 0.1), -2.2, -0.2, rng);
  EXPECT_EQ(s.edge, 2);
  EXPECT_FALSE(s.through_vertex);
}

TEST(StepInFace, LeavingThroughAVertexChoosesBothEdgesOverSeeds) {
  const TriangleMesh mesh = Strip();
  // From (0.25, 0.25) straight through vertex v2 (alpha = (1, 0)), the vertex of edges 0 and 1.
  std::set<int> edges_v2, edges_v1;
  for (std::uint64_t seed = 0; seed < 64; ++seed) {
    Rng rng(seed);
    const FaceStep s = StepInFace(mesh, Point(0, 0.25, 0.25), 1.5, -0.5, rng);
    EXPECT_TRUE(s.through_vertex);
    EXPECT_TRUE(s.edge == 0 || s.edge == 1) << s.edge;
    EXPECT_EQ(s.next_face, s.edge == 0 ? 2 : 1);
    edges_v2.insert(s.edge);
    // Through v1 (alpha = (0, 0)), the vertex of edges 0 and 2.
    const FaceStep t = StepInFace(mesh, Point(0, 0.25, 0.25), -0.5, -0.5, rng);
    EXPECT_TRUE(t.through_vertex);
    EXPECT_EQ(t.kind, t.edge == 0 ? FaceStep::Kind::kCrossed : FaceStep::Kind::kBoundary);
    edges_v1.insert(t.edge);
  }
  EXPECT_EQ(edges_v2, (std::set<int>{0, 1}));
  EXPECT_EQ(edges_v1, (std::set<int>{0, 2}));
  // The same seed makes the same choice.
  Rng a(11), b(11);
  EXPECT_EQ(StepInFace(mesh, Point(0, 0.25, 0.25), 1.5, -0.5, a).edge,
            StepInFace(mesh, Point(0, 0.25, 0.25), 1.5, -0.5, b).edge);
}

TEST(StepInFace, RefusesAnInvalidStart) {
  const TriangleMesh mesh = Strip();
  Rng rng(0);
  EXPECT_THROW(StepInFace(mesh, SurfacePoint{}, 0.1, 0.1, rng), InputError);
  EXPECT_THROW(StepInFace(mesh, Point(0, 0.1, 0.1), NAN, 0.1, rng), InputError);
}

}  // namespace
}  // namespace trigrasp
