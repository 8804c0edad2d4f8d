// TraceOnMesh: straight within a face, unfolded across edges, stopped at a boundary.
#include "trigrasp/mesh/trace.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "test_meshes.h"
#include "trigrasp/error.h"

namespace trigrasp {
namespace {

using testing_meshes::Cube;

// The face of `mesh` with outward normal `n` that holds the point p (by projection).
SurfacePoint PointOn(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const SurfacePoint s = ProjectToFace(mesh, f, p);
    if ((s.Position(mesh) - p).norm() < 1e-12) return s;
  }
  ADD_FAILURE() << "no face holds the point";
  return {};
}

TEST(TraceOnMesh, StaysInTheFaceForAShortMove) {
  const TriangleMesh mesh = Cube();
  const SurfacePoint from = PointOn(mesh, {0.2, 0.3, 1.0});
  const TraceResult t = TraceOnMesh(mesh, from, {0.0, -1.0, 0.0}, 0.05);
  EXPECT_EQ(t.crossings, 0);
  EXPECT_FALSE(t.stopped_at_boundary);
  EXPECT_NEAR((t.end.Position(mesh) - Eigen::Vector3d(0.2, 0.25, 1.0)).norm(), 0.0, 1e-12);
}

// From the top face (z = 1) towards +x over the edge x = 1: 0.3 to the edge, the remaining 0.5
// down the side face x = 1, at the same y (the direction keeps its angle to the edge). On the
// way the walk also crosses the diagonal of the top face's two triangles.
TEST(TraceOnMesh, CrossesOntoTheOrthogonalFaceUnfolded) {
  const TriangleMesh mesh = Cube();
  const SurfacePoint from = PointOn(mesh, {0.7, 0.4, 1.0});
  const TraceResult t = TraceOnMesh(mesh, from, {1.0, 0.0, 0.0}, 0.8);
  EXPECT_FALSE(t.stopped_at_boundary);
  EXPECT_GE(t.crossings, 1);
  EXPECT_NEAR(t.travelled, 0.8, 1e-12);
  EXPECT_NEAR((t.end.Position(mesh) - Eigen::Vector3d(1.0, 0.4, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(mesh.face_normals().row(t.end.face).x(), 1.0, 1e-12);
  // A slanted direction keeps its along-edge component: 45 degrees to the edge.
  const Eigen::Vector3d d = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  const TraceResult s =
      TraceOnMesh(mesh, PointOn(mesh, {0.9, 0.0, 1.0}), d, 0.1 * std::sqrt(2.0) + 0.2);
  const double across = 0.2 / std::sqrt(2.0);
  EXPECT_NEAR((s.end.Position(mesh) - Eigen::Vector3d(1.0, 0.1 + across, 1.0 - across)).norm(), 0.0,
              1e-12);
}

// An open mesh (the cube without its top): the walk stops on the boundary edge.
TEST(TraceOnMesh, StopsAtABoundaryEdge) {
  const TriangleMesh cube = Cube();
  Eigen::MatrixX3i F(10, 3);
  int k = 0;
  for (int f = 0; f < 12; ++f) {
    if (f == 2 || f == 3) continue;  // the z = +1 face
    F.row(k++) = cube.faces().row(f);
  }
  const TriangleMesh open(cube.vertices(), F);
  ASSERT_FALSE(open.closed());
  const SurfacePoint from = PointOn(open, {1.0, 0.2, 0.6});
  const TraceResult t = TraceOnMesh(open, from, {0.0, 0.0, 1.0}, 1.0);
  EXPECT_TRUE(t.stopped_at_boundary);
  EXPECT_NEAR(t.travelled, 0.4, 1e-12);
  EXPECT_NEAR((t.end.Position(open) - Eigen::Vector3d(1.0, 0.2, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_NO_THROW(t.end.Validate(open));
}

// Along a crease from its end vertex, on cubes turned so that rounding makes the direction leave
// the edge by a hair: the walk follows the edge (it once crossed back and forth between the
// crease's two faces, 100000 times, without advancing).
TEST(TraceOnMesh, FollowsACreaseFromItsVertex) {
  const TriangleMesh cube = Cube();
  for (int k = 0; k < 20; ++k) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(0.1 + 0.37 * k, Eigen::Vector3d(1.0, 2.0 + k, 3.0).normalized())
            .toRotationMatrix();
    const Eigen::MatrixX3d V = cube.vertices() * R.transpose();
    const TriangleMesh mesh(V, cube.faces());
    // Face 2 is (4, 5, 6) on z = +1; its edge 1, from vertex 5 (1, -1, 1) to 6 (1, 1, 1), is the
    // crease with the face x = +1. From vertex 5 (alpha1 = 1), 1.5 along it.
    const SurfacePoint from{2, 1.0, 0.0};
    const Eigen::Vector3d along = R * Eigen::Vector3d(0.0, 1.0, 0.0);
    const TraceResult t = TraceOnMesh(mesh, from, along, 1.5);
    EXPECT_LE(t.crossings, 4) << "turn " << k;
    EXPECT_NEAR(t.travelled, 1.5, 1e-9) << "turn " << k;
    EXPECT_NEAR((t.end.Position(mesh) - R * Eigen::Vector3d(1.0, 0.5, 1.0)).norm(), 0.0, 1e-9)
        << "turn " << k;
  }
}

TEST(TraceOnMesh, ZeroMovesStayAndBadInputIsRefused) {
  const TriangleMesh mesh = Cube();
  const SurfacePoint from = PointOn(mesh, {0.2, 0.3, 1.0});
  const TraceResult t = TraceOnMesh(mesh, from, {0.0, 0.0, 1.0}, 0.5);  // along the normal
  EXPECT_EQ(t.end.face, from.face);
  EXPECT_EQ(t.end.alpha1, from.alpha1);
  EXPECT_THROW(TraceOnMesh(mesh, from, {1.0, 0.0, 0.0}, -1.0), InputError);
  EXPECT_THROW(TraceOnMesh(mesh, from, {NAN, 0.0, 0.0}, 1.0), InputError);
}

}  // namespace
}  // namespace trigrasp
