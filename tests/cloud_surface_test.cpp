// The point-cloud GraspSurface: candidate moves, contacts, and planning on a cloud of a sphere.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "cloud_test_shapes.h"
#include "cloud/cloud_normals.h"
#include "cloud/cloud_surface.h"
#include "cloud/point_cloud.h"
#include "cloud/true_contacts.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp/friction_cone.h"
#include "trigrasp/mesh/closest_point.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::cloud {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kPi = 3.14159265358979323846;

// A (2m+1) x (2m+1) grid of spacing h in the plane z = z0 with normal (0, 0, nz).
void AddGrid(int m, double h, double z0, double nz, std::vector<Eigen::Vector3d>* P,
             std::vector<Eigen::Vector3d>* N) {
  for (int i = -m; i <= m; ++i) {
    for (int j = -m; j <= m; ++j) {
      P->emplace_back(i * h, j * h, z0);
      N->emplace_back(0, 0, nz);
    }
  }
}

Eigen::MatrixX3d Rows(const std::vector<Eigen::Vector3d>& v) {
  Eigen::MatrixX3d M(v.size(), 3);
  for (size_t i = 0; i < v.size(); ++i) M.row(i) = v[i].transpose();
  return M;
}

CloudPoint At(int i) { return CloudPoint{i}; }

TEST(CloudSurface, SixCandidatesNearTheSixTargetsInTheTangentPlane) {
  std::vector<Eigen::Vector3d> P, N;
  AddGrid(20, 0.05, 0.0, 1.0, &P, &N);  // 41 x 41 over [-1, 1]^2, D = 2 sqrt(2)
  const CloudSurface surface(Rows(P), Rows(N));
  const int centre = 20 * 41 + 20;
  ASSERT_EQ(surface.ContactAt(At(centre)).p, Eigen::Vector3d::Zero());
  const double step = 0.5;
  const double r = step * 0.1 * surface.diagonal();  // 0.1414
  Rng rng(1);
  std::vector<CloudPoint> out;
  surface.Candidates(At(centre), step, rng, &out);
  ASSERT_EQ(out.size(), 6u);
  Eigen::Vector3d t1, t2;
  TangentFrame(Eigen::Vector3d::UnitZ(), &t1, &t2);
  std::set<int> ids;
  for (int k = 0; k < 6; ++k) {
    const CloudPoint& s = out[k];
    ids.insert(s.index);
    const Eigen::Vector3d d = surface.ContactAt(s).p;
    EXPECT_LE(d.norm(), r + 1e-6);
    // The grid point nearest to p + r u_k among those within r (by brute force).
    const Eigen::Vector3d u = std::cos(k * kPi / 3) * t1 + std::sin(k * kPi / 3) * t2;
    double best = INFINITY;
    for (const Eigen::Vector3d& q : P) {
      if (q.norm() <= r && q.dot(u) > 0.0) best = std::min(best, (q - r * u).norm());
    }
    EXPECT_NEAR((d - r * u).norm(), best, 1e-6) << k;
  }
  EXPECT_EQ(ids.size(), 6u);
  EXPECT_EQ(ids.count(centre), 0u);
}

TEST(CloudSurface, NoCandidatesOnceTheRadiusIsBelowTheSpacing) {
  std::vector<Eigen::Vector3d> P, N;
  AddGrid(10, 0.1, 0.0, 1.0, &P, &N);
  const CloudSurface surface(Rows(P), Rows(N));
  Rng rng(2);
  std::vector<CloudPoint> out{At(3)};
  // r = S * 0.1 * 2.83 < 0.1 for S < 0.35.
  surface.Candidates(At(110), 0.3, rng, &out);
  EXPECT_TRUE(out.empty());
  surface.Candidates(At(110), 0.4, rng, &out);
  EXPECT_FALSE(out.empty());
}

// Two sheets 0.05 apart with opposite normals, as the two sides of a thin wall: a finger never
// jumps to the other side, however large the step.
TEST(CloudSurface, NeverCrossesAThinWall) {
  std::vector<Eigen::Vector3d> P, N;
  AddGrid(10, 0.1, 0.0, -1.0, &P, &N);
  const int sheet = static_cast<int>(P.size());
  AddGrid(10, 0.1, 0.05, 1.0, &P, &N);
  const CloudSurface surface(Rows(P), Rows(N));
  Rng rng(3);
  std::vector<CloudPoint> out;
  for (double step : {0.05, 0.2, 0.5}) {
    surface.Candidates(At(60), step, rng, &out);
    for (const CloudPoint& s : out) EXPECT_LT(s.index, sheet) << step;
    surface.Candidates(At(sheet + 60), step, rng, &out);
    for (const CloudPoint& s : out) EXPECT_GE(s.index, sheet) << step;
  }
}

TEST(CloudSurface, RandomLocationsAreUniformOverPoints) {
  std::vector<Eigen::Vector3d> P, N;
  AddGrid(1, 1.0, 0.0, 1.0, &P, &N);  // 9 points
  const CloudSurface surface(Rows(P), Rows(N));
  Rng rng(4);
  std::map<int, int> counts;
  for (int i = 0; i < 9000; ++i) ++counts[surface.RandomLocation(rng).index];
  ASSERT_EQ(counts.size(), 9u);
  for (const auto& [id, c] : counts) {
    EXPECT_GT(c, 800) << id;  // 1000 expected; 800 is more than 6 standard deviations away
    EXPECT_LT(c, 1200) << id;
  }
}

TEST(CloudSurface, RefusesBadInput) {
  Eigen::MatrixX3d P(2, 3), N(2, 3);
  P << 0, 0, 0, 1, 0, 0;
  N << 0, 0, 1, 0, 0, 2;
  EXPECT_THAT([&] { CloudSurface s(P, N); },
              ThrowsMessage<InputError>("normal 1 is not a unit vector"));
  EXPECT_THAT([&] { CloudSurface s(P, Eigen::MatrixX3d(1, 3)); },
              ThrowsMessage<InputError>("1 normals for 2 points"));
  N.row(1) << 0, 0, 1;
  const CloudSurface s(P, N);
  EXPECT_THAT([&] { s.ContactAt(At(2)); },
              ThrowsMessage<InputError>("cloud point 2 out of range [0, 2)"));
  CloudSurfaceOptions o;
  o.step_radius = 0.0;
  EXPECT_THAT([&] { CloudSurface bad(P, N, o); },
              ThrowsMessage<InputError>("step_radius must be finite and > 0, got 0"));
  o.step_radius = 0.1;
  o.max_normal_turn_deg = 180.5;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "max_normal_turn_deg must be in (0, 180], got 180.5");
}

TEST(CloudGraspModel, CentroidAndLargestDistance) {
  Eigen::MatrixX3d P(4, 3);
  P << 1, 0, 0, -1, 0, 0, 0, 3, 0, 0, -3, 0;
  const GraspModel m = CloudGraspModel(P, 0.4, 6);
  EXPECT_EQ(m.torque_origin, Eigen::Vector3d::Zero());
  EXPECT_EQ(m.torque_scale, 3.0);
  EXPECT_EQ(m.mu, 0.4);
  EXPECT_EQ(m.cone_edges, 6);
}

// An icosphere of radius 1: the icosahedron subdivided `levels` times, vertices on the sphere.
TriangleMesh Icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> V = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& v : V) v.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      V.push_back((V[a] + V[b]).normalized());
      return mid[key] = static_cast<int>(V.size()) - 1;
    };
    std::vector<Eigen::Vector3i> G;
    for (const auto& f : F) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      G.push_back({f[0], a, c});
      G.push_back({f[1], b, a});
      G.push_back({f[2], c, b});
      G.push_back({a, b, c});
    }
    F = G;
  }
  Eigen::MatrixX3d Vm(V.size(), 3);
  Eigen::MatrixX3i Fm(F.size(), 3);
  for (size_t i = 0; i < V.size(); ++i) Vm.row(i) = V[i].transpose();
  for (size_t i = 0; i < F.size(); ++i) Fm.row(i) = F[i].transpose();
  return TriangleMesh(Vm, Fm);
}

TEST(ClosestPoint, ProjectsOntoTheSphereMesh) {
  const TriangleMesh mesh = Icosphere(2);
  Rng rng(5);
  for (int i = 0; i < 20; ++i) {
    const SampledCloud c = SampleCloud(mesh, {1, 0.0}, rng);
    const Eigen::Vector3d p = c.points.row(0).transpose();
    const Eigen::Vector3d off = p + 0.01 * c.true_normals.row(0).transpose();
    const SurfacePoint s = ClosestPoint(mesh, off);
    EXPECT_LT((s.Position(mesh) - p).norm(), 1e-9);
  }
}

// On a dense noise-free cloud of a sphere, the grasp the cloud planner finds is, on the mesh,
// as good as the one the triangle walker finds on the mesh itself.
TEST(PlanGraspOnCloud, SphereCloudMatchesTheMeshPlanner) {
  const TriangleMesh mesh = Icosphere(3);  // 1280 faces
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions o;
  o.fingers = 4;
  o.K = 50;
  o.restarts = 4;
  o.seed = 7;
  o.threads = 2;
  const PlanResult on_mesh = PlanGrasp(MeshSurface(mesh), model, o);

  Rng rng(8);
  const SampledCloud c = SampleCloud(mesh, {6000, 0.0}, rng);
  const Eigen::MatrixX3d N = EstimateNormals(c.points);
  // The truth is the facet normals of a 1280-face icosphere (adjacent facets about 4 degrees
  // apart), which a plane fit across facet edges does not follow exactly: 2.33 measured.
  EXPECT_LT(CompareNormals(N, c.true_normals).mean_deg, 3.0);
  const CloudSurface surface(c.points, N);
  const CloudPlanResult on_cloud = PlanGrasp(surface, model, o);
  std::vector<Contact> contacts;
  for (const CloudPoint& s : on_cloud.contacts) contacts.push_back(surface.ContactAt(s));
  const double q_true = EvaluateQuality(ContactWrenches(TrueContacts(mesh, contacts), model)).q;
  RecordProperty("q_mesh", std::to_string(on_mesh.q));
  RecordProperty("q_belief", std::to_string(on_cloud.q));
  RecordProperty("q_true", std::to_string(q_true));
  ASSERT_GT(on_mesh.q, 0.0);
  EXPECT_NEAR(q_true, on_mesh.q, 0.1 * on_mesh.q);
  EXPECT_NEAR(on_cloud.q, q_true, 0.05 * on_mesh.q);
}

}  // namespace
}  // namespace trigrasp::cloud
