#include "trigrasp/mesh/closest_point.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "test_meshes.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/mesh/sample_surface.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

// The distance from p to the triangle (a, b, c), computed without ProjectToFace: the foot of the
// perpendicular on the plane when it falls inside the triangle (tested with signed areas), and
// otherwise the nearest of the three edges, each a clamped projection onto a segment.
double DistanceToTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                          const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  const Eigen::Vector3d foot = p - n.dot(p - a) * n;
  const double s1 = n.dot((b - a).cross(foot - a));
  const double s2 = n.dot((c - b).cross(foot - b));
  const double s3 = n.dot((a - c).cross(foot - c));
  if (s1 >= 0 && s2 >= 0 && s3 >= 0) return (p - foot).norm();
  auto segment = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    const double t = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    return (p - (u + t * (v - u))).norm();
  };
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

// The brute force: the smallest such distance over the faces that `wanted` admits.
template <typename Wanted>
double BruteForceDistance(const TriangleMesh& mesh, const Eigen::Vector3d& p, Wanted wanted) {
  double best = std::numeric_limits<double>::infinity();
  const auto& V = mesh.vertices();
  const auto& F = mesh.faces();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (!wanted(f)) continue;
    best =
        std::min(best, DistanceToTriangle(p, V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(),
                                          V.row(F(f, 2)).transpose()));
  }
  return best;
}

// Query points around a mesh: inside, outside and far away, uniform in a box three times the
// mesh's size.
std::vector<Eigen::Vector3d> Queries(const TriangleMesh& mesh, std::uint64_t seed) {
  Rng rng(seed);
  const Eigen::Vector3d lo = mesh.bbox_min(), hi = mesh.bbox_max();
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = lo[k] + (3 * Uniform01(rng) - 1) * (hi[k] - lo[k]);
    out.push_back(p);
  }
  return out;
}

void ExpectAgreesWithBruteForce(const TriangleMesh& mesh, std::uint64_t seed) {
  for (const Eigen::Vector3d& p : Queries(mesh, seed)) {
    const SurfacePoint s = ClosestPoint(mesh, p);
    ASSERT_NE(s.face, kNoFace);
    s.Validate(mesh);
    const double want = BruteForceDistance(mesh, p, [](int) { return true; });
    EXPECT_NEAR((s.Position(mesh) - p).norm(), want, 1e-12 * (1 + want)) << p.transpose();
  }
}

TEST(ClosestPoint, AgreesWithBruteForceOnTheCube) {
  ExpectAgreesWithBruteForce(testing_meshes::Cube(), 1);
}

TEST(ClosestPoint, AgreesWithBruteForceOnASphere) {
  ExpectAgreesWithBruteForce(testing_meshes::UvSphere(12, 8), 2);
}

// An open, non-convex mesh: a saddle-like height field, where the nearest face of a point below
// it is often not the one straight above.
TEST(ClosestPoint, AgreesWithBruteForceOnAnOpenHeightField) {
  const int n = 6;
  Eigen::MatrixX3d V((n + 1) * (n + 1), 3);
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double x = i - n / 2.0, y = j - n / 2.0;
      V.row(i * (n + 1) + j) << x, y, 0.2 * (x * x - y * y);
    }
  }
  Eigen::MatrixX3i F(2 * n * n, 3);
  int k = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j, b = a + 1, c = a + n + 1, d = c + 1;
      F.row(k++) << a, c, d;
      F.row(k++) << a, d, b;
    }
  }
  ExpectAgreesWithBruteForce(TriangleMesh(V, F), 3);
}

TEST(ClosestPoint, PointOnTheSurfaceIsItself) {
  const TriangleMesh cube = testing_meshes::Cube();
  const SurfacePoint s = ClosestPoint(cube, Eigen::Vector3d(0.25, -0.5, 1.0));
  EXPECT_LT((s.Position(cube) - Eigen::Vector3d(0.25, -0.5, 1.0)).norm(), 1e-15);
  EXPECT_NEAR(cube.face_normals().row(s.face).z(), 1.0, 1e-15);
}

// The cube's faces as three patches: x faces 0, y faces 1, z faces 2.
TriangleMesh CubeWithPatches() {
  const TriangleMesh cube = testing_meshes::Cube();
  std::vector<int> patch(cube.num_faces());
  for (int f = 0; f < cube.num_faces(); ++f) {
    const Eigen::Vector3d n = cube.face_normals().row(f).transpose().cwiseAbs();
    patch[f] = n.x() > 0.5 ? 0 : n.y() > 0.5 ? 1 : 2;
  }
  return TriangleMesh(cube.vertices(), cube.faces(), patch);
}

TEST(ClosestPointOnPatch, AgreesWithBruteForceOverThePatchsFaces) {
  const TriangleMesh mesh = CubeWithPatches();
  for (int patch = 0; patch < 3; ++patch) {
    for (const Eigen::Vector3d& p : Queries(mesh, 10 + patch)) {
      const SurfacePoint s = ClosestPointOnPatch(mesh, patch, p);
      ASSERT_NE(s.face, kNoFace);
      EXPECT_EQ(mesh.patch_ids()[s.face], patch);
      const double want =
          BruteForceDistance(mesh, p, [&](int f) { return mesh.patch_ids()[f] == patch; });
      EXPECT_NEAR((s.Position(mesh) - p).norm(), want, 1e-12 * (1 + want));
    }
  }
  // Just outside the +z face, the nearest x-patch point is on an edge of the x = +1 face.
  const SurfacePoint s = ClosestPointOnPatch(mesh, 0, Eigen::Vector3d(0.5, 0.0, 1.5));
  EXPECT_LT((s.Position(mesh) - Eigen::Vector3d(1.0, 0.0, 1.0)).norm(), 1e-12);
}

TEST(ClosestPointOnPatch, WithoutPatchIdsEveryFaceCounts) {
  const TriangleMesh cube = testing_meshes::Cube();
  const Eigen::Vector3d p(0.3, 2.0, -0.1);
  const SurfacePoint a = ClosestPointOnPatch(cube, 7, p), b = ClosestPoint(cube, p);
  EXPECT_EQ(a.face, b.face);
  EXPECT_EQ(a.alpha1, b.alpha1);
  EXPECT_EQ(a.alpha2, b.alpha2);
}

TEST(ClosestPointOnPatch, APatchWithoutFacesGivesNoFace) {
  const TriangleMesh mesh = CubeWithPatches();
  const SurfacePoint s = ClosestPointOnPatch(mesh, 5, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.face, kNoFace);
  EXPECT_TRUE(std::isnan(s.alpha1));
}

// A tie (a point equally far from two faces) goes to the lower face.
TEST(ClosestPoint, TiesGoToTheLowestFace) {
  const TriangleMesh cube = testing_meshes::Cube();
  // The centre is at distance 1 from all twelve faces.
  EXPECT_EQ(ClosestPoint(cube, Eigen::Vector3d::Zero()).face, 0);
}

// The tree's answers are ClosestPoint's, to the bit: the same face (ties too), the same
// coordinates, for points around, on and inside the paper's meshes.
TEST(ClosestPoints, AreClosestPointsAnswersToTheBit) {
  for (const char* name : {"cube", "sphere", "joystick", "c_shape", "teapot"}) {
    const TriangleMesh mesh =
        LoadMesh(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/" + name + ".off");
    const ClosestPoints nearest(mesh);
    std::vector<Eigen::Vector3d> points = Queries(mesh, 11);
    Rng rng(12);
    for (int i = 0; i < 200; ++i) {  // on the surface, and just off it
      const SurfacePoint s = SampleSurfacePoint(mesh, rng);
      points.push_back(s.Position(mesh));
      points.push_back(s.Position(mesh) +
                       1e-4 * (Uniform01(rng) - 0.5) * mesh.face_normals().row(s.face).transpose());
    }
    points.push_back(mesh.center_of_mass());
    for (int v = 0; v < mesh.num_vertices(); v += 7) points.push_back(mesh.vertices().row(v));
    for (const Eigen::Vector3d& p : points) {
      const SurfacePoint want = ClosestPoint(mesh, p), got = nearest(p);
      ASSERT_EQ(got.face, want.face) << name << " " << p.transpose();
      EXPECT_EQ(got.alpha1, want.alpha1);
      EXPECT_EQ(got.alpha2, want.alpha2);
    }
  }
  // The cube's centre, equally far from all twelve faces: the lowest face, as ClosestPoint.
  const TriangleMesh cube = testing_meshes::Cube();
  EXPECT_EQ(ClosestPoints(cube)(Eigen::Vector3d::Zero()).face, 0);
}

}  // namespace
}  // namespace trigrasp
