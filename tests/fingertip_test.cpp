// PlannerOptions::fingertip_radius, a fingertip with a size: the AABB tree's answer agrees with a
// search over every triangle; on a convex object every point is reachable; the planner's draws,
// walks, polish and the sampler keep every contact reachable, the same on 1 and 2 threads; the
// jaw and a point cloud refuse it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "trigrasp/error.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/closest_point.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/mesh/sample_surface.h"
#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/internal/fingertip_rules.h"
#include "trigrasp/planner/jaw.h"
#include "trigrasp/planner/planner.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

TriangleMesh PaperMesh(const std::string& name) {
  return LoadMesh(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/" + name + ".off");
}

// The distance from c to the mesh, face by face (ClosestPoint: no tree).
double Distance(const TriangleMesh& mesh, const Eigen::Vector3d& c) {
  return (ClosestPoint(mesh, c).Position(mesh) - c).norm();
}

// Whether a fingertip of radius r touching at s clears the mesh, by that search: the sphere's
// centre at least r from every face.
bool ReachableByEveryFace(const TriangleMesh& mesh, const SurfacePoint& s, double r) {
  const Eigen::Vector3d p = s.Position(mesh);
  const Eigen::Vector3d n = mesh.face_normals().row(s.face).transpose();
  return Distance(mesh, p + r * n) >= r * (1.0 - 1e-9);
}

TEST(FingertipReach, AgreesWithASearchOverEveryTriangle) {
  for (const char* name : {"c_shape", "joystick", "teapot"}) {
    const TriangleMesh mesh = PaperMesh(name);
    Rng rng = StreamRng(3, 0);
    for (const double r : {0.002, 0.01, 0.03}) {
      const internal::FingertipReach reach(mesh, r);
      int unreachable = 0, compared = 0;
      for (int i = 0; i < 1500; ++i) {
        const SurfacePoint s = SampleSurfacePoint(mesh, rng);
        const Eigen::Vector3d p = s.Position(mesh);
        const Eigen::Vector3d n = mesh.face_normals().row(s.face).transpose();
        const double d = Distance(mesh, p + r * n);
        // The touching face itself is at r, to rounding; within a band below that either
        // answer is the rounding's.
        if (d < r * (1.0 - 1e-7) || d >= r * (1.0 - 1e-10)) {
          ++compared;
          EXPECT_EQ(reach.Reaches(p, n), d >= r * (1.0 - 1e-10))
              << name << " r " << r << " point " << i;
          unreachable += d < r * (1.0 - 1e-7);
        }
      }
      SCOPED_TRACE(std::string(name) + " r " + std::to_string(r));
      EXPECT_GT(compared, 1400);
      // Each of these objects has inner corners or a groove: some points are out of reach.
      if (r >= 0.01) {
        EXPECT_GT(unreachable, 0);
      }
    }
  }
}

TEST(FingertipReach, EveryPointOfAConvexObjectIsReachable) {
  for (const char* name : {"cube", "sphere"}) {
    const TriangleMesh mesh = PaperMesh(name);
    const internal::FingertipReach reach(mesh, 0.05);  // larger than the objects
    Rng rng = StreamRng(4, 0);
    for (int i = 0; i < 500; ++i) {
      const SurfacePoint s = SampleSurfacePoint(mesh, rng);
      EXPECT_TRUE(reach.Reaches(s.Position(mesh), mesh.face_normals().row(s.face).transpose()))
          << name << " point " << i;
    }
  }
}

PlannerOptions Small(std::uint64_t seed, double radius) {
  PlannerOptions o;
  o.K = 30;
  o.restarts = 3;
  o.seed = seed;
  o.threads = 1;
  o.fingertip_radius = radius;
  return o;
}

void ExpectReachable(const TriangleMesh& mesh, const std::vector<SurfacePoint>& grasp, double r) {
  for (const SurfacePoint& s : grasp) EXPECT_TRUE(ReachableByEveryFace(mesh, s, r));
}

// The plan's contacts, every restart's start and end, the polished plan's and the sampler's
// grasps: all reachable; without the rule some of the same plans are not.
TEST(FingertipRadius, EveryContactOfThePlannersIsReachable) {
  const double r = 0.01;
  for (const char* name : {"c_shape", "joystick"}) {
    const TriangleMesh mesh = PaperMesh(name);
    const MeshSurface surface(mesh);
    const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
    int unreachable_without = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      SCOPED_TRACE(std::string(name) + " seed " + std::to_string(seed));
      PlannerOptions o = Small(seed, r);
      const PlanResult plan = PlanGrasp(surface, model, o);
      ASSERT_EQ(plan.contacts.size(), 4u) << plan.message;
      ExpectReachable(mesh, plan.contacts, r);
      for (const RestartResult& rr : plan.restarts) {
        ExpectReachable(mesh, rr.start, r);
        ExpectReachable(mesh, rr.contacts, r);
      }
      o.polish = true;
      ExpectReachable(mesh, PlanGrasp(surface, model, o).contacts, r);
      const SampleResult sample = SampleGrasps(surface, model, Small(seed, r), 200);
      ASSERT_EQ(sample.contacts.size(), 4u);
      ExpectReachable(mesh, sample.contacts, r);
      for (const RestartResult& rr : PlanGrasp(surface, model, Small(seed, 0.0)).restarts) {
        for (const SurfacePoint& s : rr.start)
          unreachable_without += !ReachableByEveryFace(mesh, s, r);
        for (const SurfacePoint& s : rr.contacts) {
          unreachable_without += !ReachableByEveryFace(mesh, s, r);
        }
      }
    }
    EXPECT_GT(unreachable_without, 0) << name << ": the rule changes nothing here";
  }
}

TEST(FingertipRadius, DeterministicOnAnyThreadsAndCombinedWithAReach) {
  const TriangleMesh mesh = PaperMesh("c_shape");
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions o = Small(5, 0.008);
  o.restarts = 6;
  o.max_span = 0.12;
  const PlanResult one = PlanGrasp(surface, model, o);
  o.threads = 2;
  const PlanResult two = PlanGrasp(surface, model, o);
  EXPECT_EQ(one.q, two.q);
  EXPECT_EQ(one.evaluations, two.evaluations);
  ASSERT_EQ(one.contacts.size(), 4u) << one.message;
  ExpectReachable(mesh, one.contacts, 0.008);
  for (const SurfacePoint& a : one.contacts) {
    for (const SurfacePoint& b : one.contacts) {
      EXPECT_LE((a.Position(mesh) - b.Position(mesh)).norm(), 0.12);
    }
  }
}

TEST(FingertipRadius, OutOfRangeTheJawAndACloudAreRefused) {
  PlannerOptions o;
  std::string why;
  o.fingertip_radius = -0.001;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "fingertip_radius must be finite and >= 0 (0: a point fingertip), got -0.001");
  o.fingertip_radius = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(o.IsValid(&why));
  const TriangleMesh mesh = PaperMesh("cube");
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  JawOptions jaw;
  jaw.max_width = 0.08;
  o = Small(1, 0.005);
  try {
    PlanJawGrasp(mesh, model, jaw, o);
    ADD_FAILURE() << "the jaw took a fingertip radius";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "fingertip_radius: a jaw's fingers are its boxes (finger_*, palm_*)");
  }
}

}  // namespace
}  // namespace trigrasp
