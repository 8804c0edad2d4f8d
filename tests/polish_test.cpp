// PolishGrasp: joint refinement never lowers Q, never leaves the mesh, reaches symmetric optima,
// and is deterministic; PlanGrasp with polish the same for any thread count.
#include "trigrasp/planner/polish.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "demo_meshes.h"
#include "test_meshes.h"
#include "trigrasp/error.h"
#include "trigrasp/internal/corner_normals.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/internal/polisher.h"
#include "trigrasp/planner/planner.h"
#include "trigrasp/quality/qhull_quality.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

using testing_meshes::Cube;
using testing_meshes::UvSphere;

std::vector<SurfacePoint> RandomStart(const TriangleMesh& mesh, std::uint64_t seed) {
  const MeshSurface surface(mesh);
  Rng rng(seed);
  std::vector<SurfacePoint> start(4);
  for (auto& p : start) p = surface.RandomLocation(rng);
  return start;
}

// The walker's optimum (one thread) from `seed`, with R restarts and K draws for the threshold.
PlanResult WalkerOptimum(const TriangleMesh& mesh, const GraspModel& model, std::uint64_t seed,
                         int restarts = 10, int K = 100) {
  PlannerOptions po;
  po.seed = seed;
  po.threads = 1;
  po.restarts = restarts;
  po.K = K;
  return PlanGrasp(MeshSurface(mesh), model, po);
}

void ExpectValid(const TriangleMesh& mesh, const std::vector<SurfacePoint>& contacts) {
  for (const SurfacePoint& p : contacts) {
    ASSERT_GE(p.face, 0);
    ASSERT_LT(p.face, mesh.num_faces());
    EXPECT_GE(p.alpha1, 0.0);
    EXPECT_GE(p.alpha2, 0.0);
    EXPECT_LE(p.alpha1 + p.alpha2, 1.0 + 1e-12);
  }
}

double QualityOf(const TriangleMesh& mesh, const GraspModel& model,
                 const std::vector<SurfacePoint>& contacts, Metric metric) {
  std::vector<Contact> c;
  for (const SurfacePoint& p : contacts) c.push_back(ContactAt(mesh, p));
  QualityOptions o;
  o.metric = metric;
  o.group_size = model.cone_edges;
  return EvaluateQuality(ContactWrenches(c, model), o).q;
}

// Over many random starts (most not in force closure) on a closed and an open mesh, with and
// without the first ascent on blended normals: Q never falls, the reported Q is the grasp's exact
// Q, and every contact stays a valid mesh point.
TEST(PolishGrasp, NeverLowersQAndNeverLeavesTheMesh) {
  const TriangleMesh cube = Cube();
  Eigen::MatrixX3i F(10, 3);
  for (int f = 0, k = 0; f < 12; ++f) {
    if (f != 2 && f != 3) F.row(k++) = cube.faces().row(f);
  }
  const TriangleMesh open(cube.vertices(), F);
  const TriangleMesh sphere = UvSphere(16, 8);
  int raised = 0, runs = 0, iteration_limits = 0;
  for (const TriangleMesh* m : {&cube, &open, &sphere}) {
    const GraspModel model = MeshGraspModel(*m, 0.5, 8);
    for (const Metric metric : {Metric::kL1, Metric::kLinf}) {
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        PolishOptions o;
        o.metric = metric;
        o.smooth_steps = seed > 5 ? 8 : 0;
        const std::vector<SurfacePoint> start = RandomStart(*m, seed - (seed > 5 ? 5 : 0));
        const PolishResult r = PolishGrasp(*m, model, start, o);
        ++runs;
        EXPECT_GE(r.q, r.start_q);
        EXPECT_EQ(r.start_q, QualityOf(*m, model, start, metric));
        EXPECT_EQ(r.q, QualityOf(*m, model, r.contacts, metric));
        ExpectValid(*m, r.contacts);
        iteration_limits += r.termination == PolishTermination::kIterationLimit;
        raised += r.q > r.start_q + 1e-6;
      }
    }
  }
  EXPECT_GT(raised, runs * 3 / 4);
  EXPECT_LT(iteration_limits, runs / 10);  // the safeguard, not the usual ending
}

// A small polished plan (K 20, 2 restarts, one thread) of seed `seed`, with `smooth_steps` steps on
// blended normals first.
PlannerOptions SmallPolishedPlan(std::uint64_t seed, int smooth_steps) {
  PlannerOptions o;
  o.K = 20;
  o.restarts = 2;
  o.seed = seed;
  o.threads = 1;
  o.polish = true;
  o.polish_options.smooth_steps = smooth_steps;
  return o;
}

// The five paper meshes and three real ones (CGAL's demo data), several seeds each: every
// restart's polish ends at or above its walk, the Q reported is the exact Q of the contacts and
// qhull's (an independent evaluator) to 1e-9, and every contact is a valid point of its mesh.
TEST(PolishGrasp, NeverLowersQOnThePaperAndRealMeshes) {
  const std::string demo = testing_meshes::DemoMeshDir();
  std::vector<std::string> files;
  for (const char* name : {"joystick", "c_shape", "teapot", "cube", "sphere"}) {
    files.push_back(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/" + name + ".off");
  }
  for (const char* name : {"elephant", "anchor", "couplingdown"}) {
    files.push_back(demo + "/data/meshes/" + name + ".off");
  }
  int restarts = 0, raised = 0, crossings = 0;
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const TriangleMesh mesh = LoadMesh(file);
    const GraspModel model = MeshGraspModel(mesh, 1.0, 8);
    for (const std::uint64_t seed : {1, 2, 3, 4}) {
      // Seed 4 with the first ascent on blended normals.
      const PlanResult plan =
          PlanGrasp(MeshSurface(mesh), model, SmallPolishedPlan(seed, seed == 4 ? 10 : 0));
      for (const RestartResult& r : plan.restarts) {
        ++restarts;
        EXPECT_GE(r.q, r.walk_q) << "seed " << seed;
        raised += r.q > r.walk_q + 1e-6;
        crossings += r.polish.crossings;
        ExpectValid(mesh, r.contacts);
        EXPECT_EQ(r.q, QualityOf(mesh, model, r.contacts, Metric::kL1)) << "seed " << seed;
      }
      std::vector<Contact> c;
      for (const SurfacePoint& p : plan.contacts) c.push_back(ContactAt(mesh, p));
      EXPECT_NEAR(plan.q, QhullQuality(ContactWrenches(c, model)).q, 1e-9) << "seed " << seed;
    }
  }
  std::filesystem::remove_all(demo);
  EXPECT_GT(raised, restarts / 2);
  EXPECT_GT(crossings, 0);  // steps across edges were taken, not only steps within faces
}

PlanResult PolishedLinfPlan(const TriangleMesh& mesh, const GraspModel& model, std::uint64_t seed,
                            int restarts) {
  PlannerOptions o;
  o.metric = Metric::kLinf;
  o.restarts = restarts;
  o.seed = seed;
  o.threads = 1;
  o.polish = true;
  return PlanGrasp(MeshSurface(mesh), model, o);
}

// Under L-infinity the polish drives grasps into ties where the fast evaluator's first path meets
// a degeneracy. On the C shape (seed 7, restarts 1 and 2) such ties once fell back to the
// reference, which refuses to enumerate the 8^4 Minkowski points of 4 contacts of 8 edges, and
// that refusal once ended the whole plan. The evaluator now resolves them on another path, so
// every grasp the polish meets is evaluated.
TEST(PolishGrasp, UnderLinfTheTiesOnTheCShapeAreEvaluated) {
  const TriangleMesh mesh =
      LoadMesh(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/c_shape.off");
  const GraspModel model = MeshGraspModel(mesh, 1.0, 8);
  const PlanResult plan = PolishedLinfPlan(mesh, model, 7, 2);
  for (const RestartResult& r : plan.restarts) {
    EXPECT_EQ(r.polish.unevaluable, 0) << r.polish.BriefReport();
    EXPECT_GT(r.q, r.walk_q) << r.polish.BriefReport();
    ExpectValid(mesh, r.contacts);
    EXPECT_EQ(r.q, QualityOf(mesh, model, r.contacts, Metric::kLinf)) << r.polish.BriefReport();
  }
}

// A plate 2e-7 thick: under L-infinity its wrench sets are nearly flat, and at some grasps every
// path of the fast evaluator meets a degeneracy, so its fallback, the reference, refuses the 8^4
// Minkowski points. Such a grasp is a step that failed, counted, and the plan ends with exact Q
// that never fell (seed 10's restart 8 meets 19 of them; should the evaluator resolve them one
// day, this test says so).
TEST(PolishGrasp, UnderLinfAGraspNoEvaluatorAnswersIsAFailedStep) {
  Eigen::MatrixX3d V(8, 3);
  V << -1, -1, -1e-7, 1, -1, -1e-7, -1, 1, -1e-7, 1, 1, -1e-7, -1, -1, 1e-7, 1, -1, 1e-7, -1, 1,
      1e-7, 1, 1, 1e-7;
  Eigen::MatrixX3i F(12, 3);
  F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1,
      3, 5, 3, 7, 5;
  const TriangleMesh mesh(V, F);
  const GraspModel model = MeshGraspModel(mesh, 1.0, 8);
  PlanResult plan;
  ASSERT_NO_THROW(plan = PolishedLinfPlan(mesh, model, 10, 8));
  int unevaluable = 0;
  for (const RestartResult& r : plan.restarts) {
    unevaluable += r.polish.unevaluable;
    EXPECT_GE(r.q, r.walk_q) << r.polish.BriefReport();
    EXPECT_TRUE(std::isfinite(r.q));
    ExpectValid(mesh, r.contacts);
    EXPECT_EQ(r.q, QualityOf(mesh, model, r.contacts, Metric::kLinf)) << r.polish.BriefReport();
    if (r.polish.unevaluable > 0) {
      EXPECT_NE(r.polish.BriefReport().find(std::to_string(r.polish.unevaluable) + " unevaluable"),
                std::string::npos)
          << r.polish.BriefReport();
    }
  }
  EXPECT_GT(unevaluable, 0);
}

// A polished walker optimum on a sphere, perturbed: the polish climbs back to it. The optimum
// of a max-min function is a point where many facets are active; the linear program over the
// facets near the nearest one finds that point, and from each perturbed start the polish ends
// within 1e-6 of it (all five within 1e-9 when this was written).
TEST(PolishGrasp, ClimbsBackToAPerturbedOptimum) {
  const TriangleMesh mesh = UvSphere(24, 12);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  // A walker optimum, then polished from perturbed copies of it: each ends within 1e-6 of the
  // best Q any of them reached, which none of them started at.
  const PlanResult plan = WalkerOptimum(mesh, model, 5);
  const PolishResult reference = PolishGrasp(mesh, model, plan.contacts);
  EXPECT_EQ(reference.termination, PolishTermination::kConverged) << reference.BriefReport();
  EXPECT_GT(reference.q, plan.q);
  Rng rng(9);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<SurfacePoint> start = reference.contacts;
    for (SurfacePoint& p : start) {
      p.alpha1 = std::clamp(p.alpha1 + jitter(rng), 0.0, 1.0);
      p.alpha2 = std::clamp(p.alpha2 + jitter(rng), 0.0, 1.0 - p.alpha1);
    }
    const PolishResult r = PolishGrasp(mesh, model, start);
    EXPECT_NEAR(r.q, reference.q, 1e-6) << r.BriefReport();
    EXPECT_GT(r.q, QualityOf(mesh, model, start, Metric::kL1));
  }
}

// The cube's best known 4-contact grasp is symmetric: four corners that span a regular
// tetrahedron, two on one face and two on the face opposite (mu 1, m 8; no grasp of 1000
// polished restarts or of the smooth baseline is higher, paper_figures/best_known.md). The
// walker alone stops short of it; with the polish every episode's best restart reaches it: Q
// within 1e-6 of qhull's Q at that grasp, at those corners.
TEST(PolishGrasp, ReachesTheCubesSymmetricTetrahedralGrasp) {
  const TriangleMesh mesh = Cube();  // [-1, 1]^3
  const GraspModel model = MeshGraspModel(mesh, 1.0, 8);
  // Corners with x y z < 0: (-1, 1, 1) and (1, 1, -1) held on the face y = 1, (-1, -1, -1) and
  // (1, -1, 1) on the face y = -1.
  const std::vector<std::pair<Eigen::Vector3d, double>> corners = {
      {{-1, 1, 1}, 1.0}, {{1, 1, -1}, 1.0}, {{-1, -1, -1}, -1.0}, {{1, -1, 1}, -1.0}};
  std::vector<Contact> symmetric;
  for (const auto& [corner, side] : corners) {
    for (int f = 0; f < mesh.num_faces(); ++f) {
      if (mesh.face_normals()(f, 1) * side < 0.5) continue;  // not the face y = side
      const SurfacePoint p = ProjectToFace(mesh, f, corner);
      if ((p.Position(mesh) - corner).norm() > 1e-12) continue;
      symmetric.push_back(ContactAt(mesh, p));
      break;
    }
  }
  ASSERT_EQ(symmetric.size(), 4u);
  QualityOptions qo;
  qo.group_size = model.cone_edges;
  const double best = QhullQuality(ContactWrenches(symmetric, model), qo).q;
  ASSERT_GT(best, 0.6);
  for (const std::uint64_t seed : {1, 2, 3}) {
    PlannerOptions po;
    po.seed = seed;
    po.threads = 1;
    po.polish = true;
    const PlanResult polished = PlanGrasp(MeshSurface(mesh), model, po);
    double walked = -1.0;  // the walker's own best: where its restarts' walks ended
    for (const RestartResult& r : polished.restarts) walked = std::max(walked, r.walk_q);
    EXPECT_LT(walked, best - 1e-3) << "seed " << seed;
    EXPECT_NEAR(polished.q, best, 1e-6) << "seed " << seed;
    // At four corners, pairwise a face diagonal apart: a regular tetrahedron.
    std::vector<Eigen::Vector3d> p;
    for (const SurfacePoint& c : polished.contacts) p.push_back(c.Position(mesh));
    for (std::size_t i = 0; i < p.size(); ++i) {
      EXPECT_NEAR(p[i].cwiseAbs().minCoeff(), 1.0, 1e-6) << "seed " << seed << " contact " << i;
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        EXPECT_NEAR((p[i] - p[j]).norm(), 2.0 * std::sqrt(2.0), 1e-6) << "seed " << seed;
      }
    }
  }
}

// Hops: on a sphere's facets the ascent ends with its contacts on edges (Q jumps across them);
// putting a contact in the face across and ascending again never lowers Q, raises it from most
// starts, and with no hops the polish is the plain ascent bit for bit.
TEST(PolishGrasp, HopsAcrossEdgesNeverLowerQAndOftenRaiseIt) {
  const TriangleMesh mesh = UvSphere(16, 8);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  int raised = 0, runs = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const std::vector<SurfacePoint> start = RandomStart(mesh, seed);
    PolishOptions o;
    const PolishResult plain = PolishGrasp(mesh, model, start, o);
    o.hops = 5;
    const PolishResult hopped = PolishGrasp(mesh, model, start, o);
    if (plain.q <= 0.0) continue;
    ++runs;
    EXPECT_GE(hopped.q, plain.q) << hopped.BriefReport();
    EXPECT_EQ(hopped.q, QualityOf(mesh, model, hopped.contacts, Metric::kL1));
    EXPECT_LE(hopped.hops, 5);
    EXPECT_GT(hopped.evaluations, plain.evaluations);
    ExpectValid(mesh, hopped.contacts);
    raised += hopped.q > plain.q + 1e-6;
    EXPECT_EQ(hopped.hops > 0, hopped.q > plain.q) << hopped.BriefReport();
    o.hops = 0;
    const PolishResult again = PolishGrasp(mesh, model, start, o);
    EXPECT_EQ(again.q, plain.q);
    EXPECT_EQ(again.evaluations, plain.evaluations);
  }
  EXPECT_GE(runs, 4);
  EXPECT_GT(raised, runs / 2);
}

TEST(PolishGrasp, IsDeterministicAndTheSameOnAnyThreadCount) {
  const TriangleMesh mesh = UvSphere(16, 8);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  const std::vector<SurfacePoint> start = RandomStart(mesh, 4);
  const PolishResult a = PolishGrasp(mesh, model, start), b = PolishGrasp(mesh, model, start);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.evaluations, b.evaluations);
  PlannerOptions o;
  o.polish = true;
  o.polish_options.hops = 2;
  o.restarts = 2;
  o.seed = 3;
  o.threads = 1;
  const MeshSurface surface(mesh);
  const PlanResult one = PlanGrasp(surface, model, o);
  o.threads = 2;
  const PlanResult two = PlanGrasp(surface, model, o);
  EXPECT_EQ(one.q, two.q);
  EXPECT_EQ(one.evaluations, two.evaluations);
  for (std::size_t r = 0; r < one.restarts.size(); ++r) {
    EXPECT_GE(one.restarts[r].q, one.restarts[r].walk_q);
    EXPECT_EQ(one.restarts[r].q, two.restarts[r].q);
  }
}

// PlannerOptions::max_evaluations with the polish, polishing every walk as it ends and the best
// walks after a screen: for bounds from the least up, the plan never makes more evaluations than
// the bound, no restart more than its evaluation_budget, the K phase and the restarts add up to
// the plan's count, and the result is the same on 1 and 3 threads; at some bound the polish hops.
TEST(PolishGrasp, MaxEvaluationsBoundsThePlansPolishOnAnyThreadCount) {
  const TriangleMesh mesh = UvSphere(16, 8);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  const MeshSurface surface(mesh);
  int hops = 0;
  for (const int best : {0, 2}) {
    PlannerOptions o;
    o.polish = true;
    o.polish_options.hops = 2;
    o.polish_options.best_restarts = best;
    o.polish_options.screen_steps = best > 0 ? 5 : 0;
    o.K = 30;
    o.restarts = 4;
    o.seed = 6;
    for (const long bound : {34L, 60L, 150L, 300L, 600L}) {
      SCOPED_TRACE("best " + std::to_string(best) + ", bound " + std::to_string(bound));
      o.max_evaluations = bound;
      o.threads = 1;
      const PlanResult one = PlanGrasp(surface, model, o);
      o.threads = 3;
      const PlanResult three = PlanGrasp(surface, model, o);
      EXPECT_LE(one.evaluations, bound);
      long sum = 0;
      for (std::size_t r = 0; r < one.restarts.size(); ++r) {
        const RestartResult& rr = one.restarts[r];
        EXPECT_LE(rr.evaluations, rr.evaluation_budget) << "restart " << r;
        sum += rr.evaluations;
        hops += rr.polished ? rr.polish.hops : 0;
        EXPECT_EQ(rr.q, three.restarts[r].q) << "restart " << r;
        EXPECT_EQ(rr.evaluations, three.restarts[r].evaluations) << "restart " << r;
      }
      EXPECT_EQ(sum + 30, one.evaluations);  // the K phase's 30 and the restarts'
      EXPECT_EQ(one.q, three.q);
      EXPECT_EQ(one.evaluations, three.evaluations);
      EXPECT_EQ(one.termination, three.termination);
    }
  }
  EXPECT_GT(hops, 0);
}

// The same locations, bit for bit.
bool SameContacts(const std::vector<SurfacePoint>& a, const std::vector<SurfacePoint>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const auto& p, const auto& q) {
    return p.face == q.face && p.alpha1 == q.alpha1 && p.alpha2 == q.alpha2;
  });
}

// PolishOptions::best_restarts: the walks are those of the plan without the polish, the restarts
// whose walks ended highest (ties: the earlier) are polished as PolishGrasp polishes their ends,
// the others keep their walks' ends, and the result is the same on any thread count; with N at
// least R it is the plan that polishes every restart as its walk ends.
TEST(PolishGrasp, PolishBestPolishesTheRestartsWhoseWalksEndedHighest) {
  const TriangleMesh mesh =
      LoadMesh(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/c_shape.off");
  const GraspModel model = MeshGraspModel(mesh, 1.0, 8);
  const MeshSurface surface(mesh);
  for (const std::uint64_t seed : {2, 5}) {
    PlannerOptions o;
    o.seed = seed;
    o.threads = 1;
    const PlanResult walks = PlanGrasp(surface, model, o);
    o.polish = true;
    o.polish_options.best_restarts = 3;
    const PlanResult best = PlanGrasp(surface, model, o);
    o.threads = 2;
    const PlanResult best2 = PlanGrasp(surface, model, o);
    std::vector<int> order(walks.restarts.size());
    for (std::size_t r = 0; r < order.size(); ++r) order[r] = static_cast<int>(r);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return walks.restarts[a].q > walks.restarts[b].q; });
    double q = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < order.size(); ++i) {
      const RestartResult& w = walks.restarts[order[i]];
      const RestartResult& b = best.restarts[order[i]];
      EXPECT_EQ(b.walk_q, w.q);
      EXPECT_EQ(b.polished, i < 3) << "seed " << seed << ", restart " << order[i];
      if (i < 3) {
        const PolishResult p = PolishGrasp(mesh, model, w.contacts);
        EXPECT_EQ(b.q, std::max(w.q, p.q));
        EXPECT_EQ(b.evaluations, w.evaluations + p.evaluations);
        if (p.q > w.q) {
          EXPECT_TRUE(SameContacts(b.contacts, p.contacts));
        }
      } else {
        EXPECT_EQ(b.q, w.q);
        EXPECT_TRUE(SameContacts(b.contacts, w.contacts));
        EXPECT_EQ(b.evaluations, w.evaluations);
      }
      EXPECT_EQ(b.q, best2.restarts[order[i]].q);
      EXPECT_TRUE(SameContacts(b.contacts, best2.restarts[order[i]].contacts));
      q = std::max(q, b.q);
    }
    EXPECT_EQ(best.q, q);
    EXPECT_EQ(best.evaluations, best2.evaluations);
    EXPECT_GT(best.q, walks.q);

    o.threads = 1;
    o.polish_options.best_restarts = o.restarts;
    const PlanResult all = PlanGrasp(surface, model, o);
    o.polish_options.best_restarts = 0;
    const PlanResult each = PlanGrasp(surface, model, o);
    EXPECT_EQ(all.q, each.q);
    EXPECT_EQ(all.evaluations, each.evaluations);
    EXPECT_TRUE(SameContacts(all.contacts, each.contacts));
    EXPECT_EQ(all.triangles_visited_all, each.triangles_visited_all);
  }
}

// PolishOptions::screen_steps: every restart's walk is polished for at most S steps (PolishGrasp
// with max_iterations S, no hops); the N restarts highest after that (ties: the earlier) go on
// with PolishGrasp from the screen's end when the screen stopped at its step limit, and the
// polish counts both stages; the others keep their screens' ends. The same on any thread count;
// with S no fewer than the polish's own limit, the plan that polishes every restart.
TEST(PolishGrasp, PolishScreenGoesOnWithTheRestartsHighestAfterTheirScreens) {
  const TriangleMesh mesh =
      LoadMesh(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/c_shape.off");
  const GraspModel model = MeshGraspModel(mesh, 1.0, 8);
  const MeshSurface surface(mesh);
  constexpr int kScreen = 4, kBest = 3;
  int continued = 0, reordered = 0;
  for (const std::uint64_t seed : {2, 5, 7}) {
    PlannerOptions o;
    o.seed = seed;
    o.threads = 1;
    const PlanResult walks = PlanGrasp(surface, model, o);
    o.polish = true;
    o.polish_options.best_restarts = kBest;
    o.polish_options.screen_steps = kScreen;
    const PlanResult plan = PlanGrasp(surface, model, o);
    o.threads = 2;
    const PlanResult plan2 = PlanGrasp(surface, model, o);
    PolishOptions screen_options;
    screen_options.max_iterations = kScreen;
    const int R = static_cast<int>(walks.restarts.size());
    std::vector<PolishResult> screens(R);
    std::vector<double> screened_q(R);
    for (int r = 0; r < R; ++r) {
      screens[r] = PolishGrasp(mesh, model, walks.restarts[r].contacts, screen_options);
      screened_q[r] = std::max(walks.restarts[r].q, screens[r].q);
    }
    std::vector<int> order(R), by_walk(R);
    for (int r = 0; r < R; ++r) order[r] = by_walk[r] = r;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return screened_q[a] > screened_q[b]; });
    std::stable_sort(by_walk.begin(), by_walk.end(),
                     [&](int a, int b) { return walks.restarts[a].q > walks.restarts[b].q; });
    if (!std::is_permutation(order.begin(), order.begin() + kBest, by_walk.begin())) ++reordered;
    double q = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < R; ++i) {
      const int r = order[i];
      const RestartResult& w = walks.restarts[r];
      const RestartResult& p = plan.restarts[r];
      const PolishResult& s = screens[r];
      const std::vector<SurfacePoint>& screen_end = s.q > w.q ? s.contacts : w.contacts;
      EXPECT_TRUE(p.polished);
      EXPECT_EQ(p.walk_q, w.q);
      const bool goes_on = i < kBest && s.termination == PolishTermination::kIterationLimit;
      EXPECT_EQ(p.polish_continued, goes_on) << "seed " << seed << ", restart " << r;
      if (goes_on) {
        ++continued;
        const PolishResult c = PolishGrasp(mesh, model, screen_end);
        EXPECT_EQ(p.q, std::max(screened_q[r], c.q));
        EXPECT_EQ(p.evaluations, w.evaluations + s.evaluations + c.evaluations);
        EXPECT_EQ(p.polish.iterations, s.iterations + c.iterations);
        EXPECT_EQ(p.polish.accepted, s.accepted + c.accepted);
        EXPECT_EQ(p.polish.start_q, s.start_q);
        EXPECT_EQ(p.polish.termination, c.termination);
        if (c.q > screened_q[r]) {
          EXPECT_TRUE(SameContacts(p.contacts, c.contacts));
        }
      } else {
        EXPECT_EQ(p.q, screened_q[r]);
        EXPECT_TRUE(SameContacts(p.contacts, screen_end));
        EXPECT_EQ(p.evaluations, w.evaluations + s.evaluations);
        EXPECT_EQ(p.polish.iterations, s.iterations);
      }
      EXPECT_EQ(p.q, plan2.restarts[r].q);
      EXPECT_TRUE(SameContacts(p.contacts, plan2.restarts[r].contacts));
      q = std::max(q, p.q);
    }
    EXPECT_EQ(plan.q, q);
    EXPECT_EQ(plan.evaluations, plan2.evaluations);

    // A screen as long as the polish's own limit ends every ascent: nothing goes on, and the plan
    // is the polish of every restart.
    o.threads = 1;
    o.polish_options.screen_steps = o.polish_options.max_iterations;
    const PlanResult full = PlanGrasp(surface, model, o);
    o.polish_options.best_restarts = o.polish_options.screen_steps = 0;
    const PlanResult each = PlanGrasp(surface, model, o);
    EXPECT_EQ(full.q, each.q);
    EXPECT_EQ(full.evaluations, each.evaluations);
    EXPECT_TRUE(SameContacts(full.contacts, each.contacts));
    for (int r = 0; r < R; ++r) EXPECT_FALSE(full.restarts[r].polish_continued);
  }
  // The seeds are chosen so that the test sees both: some screen goes on, and the screen ranks
  // the restarts otherwise than their walks do.
  EXPECT_GT(continued, 0);
  EXPECT_GT(reordered, 0);
}

// Corner normals: on the paper's UV sphere each is within 2 degrees of the radial direction at its
// vertex (the faces' own normals are up to 8 degrees off it); on the cube, every edge sharp, each
// is its face's normal exactly; on an open strip of two faces bent by 20 degrees, the corners on
// the shared edge are the area-weighted mean of the two normals (the fan walked both ways from a
// boundary) and the others their faces' own.
// The paper's sphere (482 vertices): its worst corner normal is 1.93 degrees off the radial, its
// worst face normal at a vertex 7.93 degrees.
constexpr double kSphereCornerDegrees = 2.0;
TEST(CornerNormals, FollowTheSphereKeepSharpEdgesAndWalkOpenFans) {
  const TriangleMesh sphere =
      LoadMesh(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/sphere.off");
  internal::CornerNormals on_sphere(sphere, std::cos(M_PI / 6.0));
  double worst = 0.0, worst_face = 0.0;
  for (int f = 0; f < sphere.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d radial = sphere.vertices().row(sphere.faces()(f, k)).normalized();
      const Eigen::Vector3d face = sphere.face_normals().row(f);
      worst = std::max(worst, std::acos(std::min(1.0, on_sphere.AtCorner(f, k).dot(radial))));
      worst_face = std::max(worst_face, std::acos(std::min(1.0, face.dot(radial))));
    }
    const SurfacePoint centre{f, 1.0 / 3.0, 1.0 / 3.0};
    EXPECT_NEAR(on_sphere.At(centre).norm(), 1.0, 1e-12);
  }
  EXPECT_LT(worst * 180.0 / M_PI, kSphereCornerDegrees);
  EXPECT_GT(worst_face * 180.0 / M_PI, 3.5 * kSphereCornerDegrees);

  const TriangleMesh cube = Cube();
  internal::CornerNormals on_cube(cube, std::cos(M_PI / 6.0));
  for (int f = 0; f < cube.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(on_cube.AtCorner(f, k), Eigen::Vector3d(cube.face_normals().row(f)));
    }
    EXPECT_EQ(on_cube.At(SurfacePoint{f, 0.2, 0.3}), Eigen::Vector3d(cube.face_normals().row(f)));
  }

  const double t = 20.0 * M_PI / 180.0;
  // Face 0 (0, 1, 2) is bent up by t about the x axis, the edge it shares with face 1 (0, 3, 1),
  // which has twice its area.
  Eigen::MatrixX3d V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, std::cos(t), std::sin(t), 0, -2, 0;
  Eigen::MatrixX3i F(2, 3);
  F << 0, 1, 2, 0, 3, 1;
  const TriangleMesh strip(V, F);
  internal::CornerNormals on_strip(strip, std::cos(M_PI / 6.0));
  const Eigen::Vector3d n0 = strip.face_normals().row(0), n1 = strip.face_normals().row(1);
  const Eigen::Vector3d mean =
      (strip.face_areas()(0) * n0 + strip.face_areas()(1) * n1).normalized();
  EXPECT_GT(std::acos(n0.dot(n1)), 0.3);  // bent
  // The mesh may orient its faces otherwise than given: corners by their vertices.
  const auto at = [&](internal::CornerNormals& normals, int f, int vertex) {
    for (int k = 0; k < 3; ++k) {
      if (strip.faces()(f, k) == vertex) return normals.AtCorner(f, k);
    }
    ADD_FAILURE() << "face " << f << " has no vertex " << vertex;
    return Eigen::Vector3d(Eigen::Vector3d::Zero());
  };
  for (const int f : {0, 1}) {
    EXPECT_LT((at(on_strip, f, 0) - mean).norm(), 1e-15);  // on the shared edge
    EXPECT_LT((at(on_strip, f, 1) - mean).norm(), 1e-15);  // on it too
  }
  EXPECT_EQ(at(on_strip, 0, 2), n0);                                    // face 0's alone
  EXPECT_EQ(at(on_strip, 1, 3), n1);                                    // face 1's alone
  internal::CornerNormals sharp(strip, std::cos(10.0 * M_PI / 180.0));  // 20 degrees is sharp
  EXPECT_EQ(at(sharp, 0, 0), n0);
  EXPECT_EQ(at(sharp, 1, 1), n1);
}

// On the paper's sphere the first ascent on blended normals passes edges at which the ascent on
// the faces' normals stops: over six plans of two polished restarts each, the mean Q is higher
// by more than 0.005 (0.6464 against 0.6338; measured, deterministic by the seeds).
TEST(PolishGrasp, SmoothStepsRaiseQOnTheSphere) {
  const TriangleMesh mesh =
      LoadMesh(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/sphere.off");
  const GraspModel model = MeshGraspModel(mesh, 1.0, 8);
  double plain = 0.0, blended = 0.0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    plain += PlanGrasp(MeshSurface(mesh), model, SmallPolishedPlan(seed, 0)).q / 6.0;
    const PlanResult r = PlanGrasp(MeshSurface(mesh), model, SmallPolishedPlan(seed, 10));
    blended += r.q / 6.0;
    for (const RestartResult& restart : r.restarts) {
      EXPECT_GT(restart.polish.smooth_iterations, 0);
      EXPECT_GE(restart.q, restart.walk_q);
    }
  }
  EXPECT_GT(blended, plain + 0.005);
}

// The paper's sphere scaled by 1e80: products of squared lengths overflow in some steps'
// geometry, whose coordinates then come out non-finite. Such a step is one that failed; the
// polish goes on, never lowers Q, and ends on the mesh (it once threw "non-finite coordinates"
// out of the plan).
TEST(PolishGrasp, AStepWhoseGeometryOverflowsIsAStepThatFailed) {
  const TriangleMesh unit =
      LoadMesh(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/sphere.off");
  const TriangleMesh mesh(unit.vertices() * 1e80, unit.faces());
  const GraspModel model = MeshGraspModel(mesh, 1.0, 8);
  int raised = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (const int hops : {0, 1}) {
      PlannerOptions o = SmallPolishedPlan(seed, 0);
      o.restarts = 4;
      o.polish_options.hops = hops;
      const PlanResult plan = PlanGrasp(MeshSurface(mesh), model, o);
      for (const RestartResult& r : plan.restarts) {
        EXPECT_GE(r.q, r.walk_q) << "seed " << seed;
        raised += r.q > r.walk_q + 1e-6;
        ExpectValid(mesh, r.contacts);
      }
    }
  }
  EXPECT_GT(raised, 0);
}

// On the cube every corner normal is its face's (above), so the first ascent on blended normals
// is the ascent on the faces' normals cut after smooth_steps steps: the polish is that ascent,
// then the ascent from where it stopped, ending at the better of that and the start.
TEST(PolishGrasp, SmoothStepsOnTheCubeAreAnAscentCutAndResumed) {
  const TriangleMesh mesh = Cube();
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  int cut = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const std::vector<SurfacePoint> start = RandomStart(mesh, seed);
    PolishOptions smooth;
    smooth.smooth_steps = 3;
    const PolishResult r = PolishGrasp(mesh, model, start, smooth);
    PolishOptions first;
    first.max_iterations = 3;
    const PolishResult a = PolishGrasp(mesh, model, start, first);
    const PolishResult b = PolishGrasp(mesh, model, a.contacts);
    EXPECT_EQ(r.start_q, a.start_q) << "seed " << seed;
    EXPECT_EQ(r.q, std::max(a.start_q, b.q)) << "seed " << seed;
    EXPECT_EQ(r.smooth_iterations, a.iterations) << "seed " << seed;
    EXPECT_EQ(r.iterations, a.iterations + b.iterations) << "seed " << seed;
    EXPECT_EQ(r.termination, b.termination) << "seed " << seed;
    if (b.q > a.start_q) {
      EXPECT_TRUE(SameContacts(r.contacts, b.contacts)) << "seed " << seed;
    }
    cut += a.termination == PolishTermination::kIterationLimit;
  }
  EXPECT_GT(cut, 0);  // some first ascents were cut, not all ended by themselves
}

TEST(PolishGrasp, RefusesBadOptionsInItsOwnWords) {
  const TriangleMesh mesh = Cube();
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PolishOptions o;
  o.bundle_size = 0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "bundle_size must be at least 1, got 0");
  try {
    PolishGrasp(mesh, model, RandomStart(mesh, 1), o);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "bundle_size must be at least 1, got 0");
  }
  EXPECT_THROW(PolishGrasp(mesh, model, {}, {}), InputError);
  o = PolishOptions{};
  o.bfgs_switch_threshold = -1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "bfgs_switch_threshold must be finite and >= 0, got -1");
  o = PolishOptions{};
  o.smooth_steps = -2;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "smooth_steps must be non-negative (0: none), got -2");
  o = PolishOptions{};
  o.max_evaluations = 5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error,
            "max_evaluations must be 0 (no bound) or at least 6 (the start, a step of up to 3 "
            "evaluations and the end's check of up to 2), got 5");
}

// The planner's time limit reaches into the polish: with its deadline passed, the polish takes
// no step (its start evaluated, its grasp the start's) and says so; with a deadline far ahead it
// is PolishGrasp's polish.
TEST(PolishGrasp, APassedDeadlineEndsThePolishBeforeItsNextStep) {
  const TriangleMesh mesh = UvSphere(16, 8);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  const std::vector<SurfacePoint> start = WalkerOptimum(mesh, model, 3, 2, 30).contacts;
  PolishOptions o;
  o.hops = 2;
  const PolishResult free = PolishGrasp(mesh, model, start, o);
  ASSERT_GT(free.iterations, 0);
  const auto now = std::chrono::steady_clock::now();
  internal::Polisher late(mesh, model, o);
  late.set_deadline(now - std::chrono::seconds(1));
  const PolishResult r = late.Run(start);
  EXPECT_EQ(r.termination, PolishTermination::kTimeLimit);
  EXPECT_EQ(PolishTerminationName(r.termination), std::string("time_limit"));
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.evaluations, 1);
  EXPECT_EQ(r.q, r.start_q);
  EXPECT_EQ(r.hops, 0);
  internal::Polisher early(mesh, model, o);
  early.set_deadline(now + std::chrono::hours(1));
  const PolishResult e = early.Run(start);
  EXPECT_EQ(e.q, free.q);
  EXPECT_EQ(e.evaluations, free.evaluations);
  EXPECT_EQ(e.termination, free.termination);
}

// max_evaluations bounds the whole polish (the ascent on blended normals, the ascent, its hops and
// the end's check): from every bound between the least and what the unbounded polish spends, the
// polish evaluates no more than the bound, ends with kEvaluationLimit, never below its start,
// and is the same when run again; the polish goes on hopping while the bound allows (a bound that
// leaves room for the first ascent and a hop has hops); a bound above what it spends changes
// nothing.
TEST(PolishGrasp, MaxEvaluationsBoundsEveryStageOfThePolish) {
  const TriangleMesh mesh = UvSphere(16, 8);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  int hopped_under_a_bound = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const std::vector<SurfacePoint> start = WalkerOptimum(mesh, model, seed, 2, 30).contacts;
    PolishOptions o;
    o.hops = 3;
    o.smooth_steps = seed % 2 == 0 ? 5 : 0;
    const PolishResult free = PolishGrasp(mesh, model, start, o);
    ASSERT_GT(free.evaluations, 20) << free.BriefReport();
    // The first ascent's own cost (the polish without hops), and a bound between it and the whole.
    PolishOptions ascent = o;
    ascent.hops = 0;
    const long first = PolishGrasp(mesh, model, start, ascent).evaluations;
    for (const long bound : {kMinPolishEvaluations, kMinPolishEvaluations + 7, free.evaluations / 2,
                             first + 12, free.evaluations - 1}) {
      if (bound < kMinPolishEvaluations || bound >= free.evaluations) continue;
      SCOPED_TRACE("seed " + std::to_string(seed) + ", bound " + std::to_string(bound));
      o.max_evaluations = bound;
      const PolishResult r = PolishGrasp(mesh, model, start, o);
      EXPECT_LE(r.evaluations, bound) << r.BriefReport();
      EXPECT_EQ(r.termination, PolishTermination::kEvaluationLimit) << r.BriefReport();
      EXPECT_GE(r.q, r.start_q);
      EXPECT_EQ(r.q, QualityOf(mesh, model, r.contacts, Metric::kL1));
      ExpectValid(mesh, r.contacts);
      const PolishResult again = PolishGrasp(mesh, model, start, o);
      EXPECT_EQ(again.q, r.q);
      EXPECT_EQ(again.evaluations, r.evaluations);
      if (bound == first + 12 && r.hops > 0) ++hopped_under_a_bound;
    }
    o.max_evaluations = free.evaluations + 100;
    const PolishResult loose = PolishGrasp(mesh, model, start, o);
    EXPECT_EQ(loose.q, free.q);
    EXPECT_EQ(loose.evaluations, free.evaluations);
    EXPECT_EQ(loose.termination, free.termination);
  }
  EXPECT_GT(hopped_under_a_bound, 0);
}

// Near its end an ascent of linear steps zigzags along a ridge of few facets: the linear
// program's step goes to the trust region's corner, overshoots the ridge's curvature, fails, and
// the region halves, over and over for the last 1e-4 of Q. The step with curvature on the active
// set (bfgs_switch_threshold) ends it in fewer evaluations. From the walker's optima on three
// meshes, 6 seeds each: with it, every ascent still ends converged and at or above its start, the
// mean Q reached is not lower by 1e-4 (it was the same or higher when this was written), and the
// evaluations are fewer by more than 10% (by 20-37%).
TEST(PolishGrasp, CurvatureStepsEndTheAscentInFewerEvaluations) {
  const std::string meshes = std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/";
  for (const TriangleMesh& mesh :
       {LoadMesh(meshes + "c_shape.off"), LoadMesh(meshes + "joystick.off"), UvSphere(24, 12)}) {
    SCOPED_TRACE(std::to_string(mesh.num_faces()) + " faces");
    const GraspModel model = MeshGraspModel(mesh, 1.0, 8);
    long linear_evaluations = 0, curved_evaluations = 0;
    double linear_q = 0.0, curved_q = 0.0;
    const int seeds = 6;
    for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
      const PlanResult plan = WalkerOptimum(mesh, model, seed, 1, 20);
      PolishOptions o;
      const PolishResult curved = PolishGrasp(mesh, model, plan.contacts, o);
      o.bfgs_switch_threshold = 0.0;
      const PolishResult linear = PolishGrasp(mesh, model, plan.contacts, o);
      for (const PolishResult* r : {&curved, &linear}) {
        EXPECT_EQ(r->termination, PolishTermination::kConverged) << r->BriefReport();
        EXPECT_GE(r->q, plan.q);
        EXPECT_EQ(r->q, QualityOf(mesh, model, r->contacts, Metric::kL1));
        ExpectValid(mesh, r->contacts);
      }
      linear_evaluations += linear.evaluations;
      curved_evaluations += curved.evaluations;
      linear_q += linear.q;
      curved_q += curved.q;
    }
    EXPECT_GT(curved_q / seeds, linear_q / seeds - 1e-4);
    EXPECT_LT(curved_evaluations, 0.9 * linear_evaluations)
        << curved_evaluations << " against " << linear_evaluations;
  }
}

// Q jumps across every edge of a faceted surface (the contact's normal does), which the model,
// made in the contacts' faces, cannot see. Where an ascent ends with a contact on such an edge,
// a step across it fails however small it is. A failed crossing's shortfall is kept, so the
// ascent ends there instead of halving its trust region again and again (it did, 20 to 30
// times, before: a failed step is one that halves it). From the walker's optima on three curved
// meshes, the ascents fail fewer than 10 steps each on average and end converged.
TEST(PolishGrasp, EndsAtAnEdgeWhoseCrossingFailsWithoutShrinkingToNothing) {
  const std::string meshes = std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/";
  for (const TriangleMesh& mesh :
       {UvSphere(24, 12), LoadMesh(meshes + "sphere.off"), LoadMesh(meshes + "teapot.off")}) {
    const GraspModel model = MeshGraspModel(mesh, 1.0, 8);
    int failed = 0, runs = 0;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const PlanResult plan = WalkerOptimum(mesh, model, seed, 1, 20);
      const PolishResult r = PolishGrasp(mesh, model, plan.contacts);
      EXPECT_EQ(r.termination, PolishTermination::kConverged) << r.BriefReport();
      EXPECT_GE(r.q, plan.q);
      failed += r.iterations - r.accepted;
      ++runs;
    }
    EXPECT_LT(failed, 10 * runs) << mesh.num_faces() << " faces";
  }
}

}  // namespace
}  // namespace trigrasp
