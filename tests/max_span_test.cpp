// PlannerOptions::max_span, a hand's reach: draws, walks, polish and the sampler keep every pair
// of contacts within it, a reach that binds nothing changes nothing, and one that nothing fits
// ends the plan without a grasp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "trigrasp/error.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/planner.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

const char* const kMeshes[] = {"joystick", "c_shape", "teapot", "cube", "sphere"};

TriangleMesh PaperMesh(const std::string& name) {
  return LoadMesh(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/" + name + ".off");
}

// The largest distance between two of the locations.
double Span(const TriangleMesh& mesh, const std::vector<SurfacePoint>& grasp) {
  double span = 0.0;
  for (const SurfacePoint& a : grasp) {
    for (const SurfacePoint& b : grasp) {
      span = std::max(span, (a.Position(mesh) - b.Position(mesh)).norm());
    }
  }
  return span;
}

PlannerOptions Small(std::uint64_t seed) {
  PlannerOptions o;
  o.K = 30;
  o.restarts = 3;
  o.seed = seed;
  o.threads = 1;
  return o;
}

// On the five meshes and random reaches from a fifth to the whole of the object's size: the
// plan's contacts, every restart's start and end, the polished plan's and the sampler's best
// grasp are all within reach.
TEST(MaxSpan, NoPairFartherApartThanTheReach) {
  Rng rng = StreamRng(7, 0);
  for (const char* name : kMeshes) {
    const TriangleMesh mesh = PaperMesh(name);
    const MeshSurface surface(mesh);
    const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
    const double size = (mesh.bbox_max() - mesh.bbox_min()).norm();
    for (int trial = 0; trial < 3; ++trial) {
      PlannerOptions o = Small(100 + trial);
      o.max_span = size * (0.2 + 0.8 * Uniform01(rng));
      SCOPED_TRACE(std::string(name) + " max_span " + std::to_string(o.max_span));
      const PlanResult plan = PlanGrasp(surface, model, o);
      ASSERT_EQ(plan.contacts.size(), 4u) << plan.message;
      EXPECT_LE(Span(mesh, plan.contacts), o.max_span);
      for (const RestartResult& r : plan.restarts) {
        EXPECT_LE(Span(mesh, r.start), o.max_span);
        EXPECT_LE(Span(mesh, r.contacts), o.max_span);
      }
      o.polish = true;
      const PlanResult polished = PlanGrasp(surface, model, o);
      EXPECT_LE(Span(mesh, polished.contacts), o.max_span);
      EXPECT_GE(polished.q, plan.q - 1e-12);  // the same walks, then a polish that only rises
      const SampleResult sample = SampleGrasps(surface, model, Small(5), 300);
      PlannerOptions so = Small(5);
      so.max_span = o.max_span;
      const SampleResult within = SampleGrasps(surface, model, so, 300);
      ASSERT_EQ(within.contacts.size(), 4u);
      EXPECT_LE(Span(mesh, within.contacts), o.max_span);
      EXPECT_EQ(within.evaluations + within.failed_draws, 300);
      EXPECT_EQ(sample.evaluations, 300);
    }
  }
}

// A reach no grasp comes near is no rule: the same draws (one uniform point per contact, each
// accepted at once), the same walk, bit for bit.
TEST(MaxSpan, AReachThatBindsNothingChangesNothing) {
  const TriangleMesh mesh = PaperMesh("joystick");
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions o = Small(3);
  const PlanResult free = PlanGrasp(surface, model, o);
  o.max_span = 1e6;
  const PlanResult wide = PlanGrasp(surface, model, o);
  EXPECT_EQ(free.q, wide.q);
  EXPECT_EQ(free.evaluations, wide.evaluations);
  ASSERT_EQ(free.contacts.size(), wide.contacts.size());
  for (std::size_t i = 0; i < free.contacts.size(); ++i) {
    EXPECT_EQ(free.contacts[i].face, wide.contacts[i].face);
    EXPECT_EQ(free.contacts[i].alpha1, wide.contacts[i].alpha1);
  }
}

// A reach that binds: the grasp is worse than the free one on the cube (whose best 4-finger
// grasps span it), and the result does not depend on the number of threads.
TEST(MaxSpan, BindingReachIsDeterministicOnAnyThreads) {
  const TriangleMesh mesh = PaperMesh("cube");
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions o = Small(11);
  o.restarts = 6;
  o.max_span = 0.04;  // a 5 cm cube: opposite faces are 5 cm apart
  const PlanResult one = PlanGrasp(surface, model, o);
  o.threads = 2;
  const PlanResult two = PlanGrasp(surface, model, o);
  EXPECT_EQ(one.q, two.q);
  EXPECT_EQ(one.evaluations, two.evaluations);
  EXPECT_LE(Span(mesh, one.contacts), 0.04);
  // No two contacts on opposite faces: at most 0.04 apart they cannot be.
  for (const SurfacePoint& a : one.contacts) {
    for (const SurfacePoint& b : one.contacts) {
      EXPECT_GT(mesh.face_normals().row(a.face).dot(mesh.face_normals().row(b.face)), -0.5);
    }
  }
}

// A reach nothing fits: no admissible grasp, said as such, with no contacts.
TEST(MaxSpan, AReachNothingFitsEndsWithoutAGrasp) {
  const TriangleMesh mesh = PaperMesh("cube");
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions o = Small(1);
  o.max_span = 1e-9;
  const PlanResult plan = PlanGrasp(surface, model, o);
  EXPECT_EQ(plan.termination, PlanTermination::kNoAdmissibleGrasp);
  EXPECT_TRUE(plan.contacts.empty());
  EXPECT_FALSE(plan.force_closure);
  EXPECT_EQ(plan.q, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(plan.message,
            "none of the K = 30 random draws found a grasp with every pair of contacts at most "
            "1e-09 apart");
  const SampleResult sample = SampleGrasps(surface, model, o, 20);
  EXPECT_EQ(sample.termination, SampleTermination::kNoAdmissibleGrasp);
  EXPECT_TRUE(sample.contacts.empty());
  EXPECT_EQ(sample.failed_draws, 20);
  EXPECT_EQ(sample.evaluations, 0);
}

TEST(MaxSpan, ZeroOrNegativeReachIsRefused) {
  const TriangleMesh mesh = PaperMesh("cube");
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  for (const double span : {0.0, -1.0, std::nan("")}) {
    PlannerOptions o = Small(1);
    o.max_span = span;
    try {
      PlanGrasp(surface, model, o);
      ADD_FAILURE() << "max_span " << span << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("max_span must be > 0 (infinity: no bound), got ", 0),
                0u)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace trigrasp
