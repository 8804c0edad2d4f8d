// Algorithms 1 and 2 through the public API. Longer than one room: every property is a short test
// of its own (local optimality, rounds, readings, safeguards, thread independence, replay), and
// they share the small meshes and option helpers at the top.
#include "trigrasp/planner/planner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "test_meshes.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/planner/internal/draw_search.h"
#include "trigrasp/planner/internal/grasp_evaluator.h"
#include "trigrasp/planner/internal/grasp_rules.h"
#include "trigrasp/planner/internal/random_grasp.h"
#include "trigrasp/quality/quality.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

using testing_meshes::Cube;
TriangleMesh Sphere(int segments, int rings) { return testing_meshes::UvSphere(segments, rings); }

// An open box: the cube without its top (z = +1) face.
TriangleMesh OpenBox() {
  const TriangleMesh cube = Cube();
  Eigen::MatrixX3i F(10, 3);
  int k = 0;
  for (int f = 0; f < 12; ++f) {
    if (f == 2 || f == 3) continue;
    F.row(k++) = cube.faces().row(f);
  }
  return TriangleMesh(cube.vertices(), F);
}

PlannerOptions SmallOptions(std::uint64_t seed) {
  PlannerOptions o;
  o.K = 30;
  o.restarts = 3;
  o.seed = seed;
  o.threads = 1;
  return o;
}

bool AreNeighbours(const TriangleMesh& mesh, int f, int g) {
  for (int e = 0; e < 3; ++e) {
    if (mesh.neighbours()(f, e) == g) return true;
  }
  return false;
}

TEST(PlanGrasp, FindsForceClosureOnCubeAndSphere) {
  for (const TriangleMesh& mesh : {Cube(), Sphere(16, 8)}) {
    const MeshSurface surface(mesh);
    const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
    const PlanResult r = PlanGrasp(surface, model, SmallOptions(7));
    EXPECT_TRUE(r.force_closure);
    EXPECT_GT(r.q, 0.0);
    ASSERT_EQ(r.contacts.size(), 4u);
    EXPECT_EQ(r.q, r.restarts[r.best_restart].q);
    for (const RestartResult& rr : r.restarts) EXPECT_LE(rr.q, r.q);
    EXPECT_EQ(r.evaluations, r.full_evaluations + r.pruned_evaluations);
  }
}

TEST(PlanGrasp, ImprovementsNeverLowerQ) {
  const TriangleMesh mesh = Sphere(16, 8);
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const PlanResult r = PlanGrasp(surface, model, SmallOptions(seed));
    for (const RestartResult& rr : r.restarts) {
      EXPECT_GE(rr.start_q, r.threshold);
      ASSERT_FALSE(rr.accepted_q.empty());
      EXPECT_EQ(rr.accepted_q.front(), rr.start_q);
      for (size_t k = 1; k < rr.accepted_q.size(); ++k) {
        EXPECT_GT(rr.accepted_q[k], rr.accepted_q[k - 1]);
      }
      EXPECT_EQ(rr.accepted_q.back(), rr.q);
    }
  }
}

// At convergence no move of Eqs. 5-10 that stays in the finger's face improves Q: those moves
// are deterministic, so re-running Algorithm 2 at the final step cannot move the finger in-face.
TEST(PlanGrasp, ConvergedGraspIsLocalOptimumOfInFaceMoves) {
  const TriangleMesh mesh = Cube();
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  const PlanResult r = PlanGrasp(surface, model, SmallOptions(3));
  int checked = 0;
  for (const RestartResult& rr : r.restarts) {
    if (rr.termination != RestartTermination::kNoImprovement) continue;  // ended by the step
    std::vector<Contact> contacts;
    for (const auto& p : rr.contacts) contacts.push_back(surface.ContactAt(p));
    for (size_t i = 0; i < rr.contacts.size(); ++i) {
      Rng rng(99);
      std::vector<SurfacePoint> candidates;
      surface.Candidates(rr.contacts[i], rr.final_step, rng, &candidates);
      for (const SurfacePoint& c : candidates) {
        if (c.face != rr.contacts[i].face) continue;
        auto moved = contacts;
        moved[i] = surface.ContactAt(c);
        const double q = EvaluateQuality(ContactWrenches(moved, model)).q;
        // A move counts only when it gains more than min_improvement.
        EXPECT_LE(q, rr.q + PlannerOptions().min_improvement)
            << "finger " << i << " can still improve";
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(PlanGrasp, RoundsEndWhenAWholeRoundImprovesNothing) {
  const TriangleMesh mesh = Sphere(16, 8);
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  const PlanResult r = PlanGrasp(surface, model, SmallOptions(5));
  for (const RestartResult& rr : r.restarts) {
    ASSERT_EQ(static_cast<int>(rr.improved_fingers.size()), rr.rounds);
    for (int k = 0; k + 1 < rr.rounds; ++k) EXPECT_GT(rr.improved_fingers[k], 0);
    if (rr.termination == RestartTermination::kNoImprovement) {
      EXPECT_EQ(rr.improved_fingers.back(), 0);
    } else {
      EXPECT_EQ(rr.termination, RestartTermination::kStepBelowMinimum);
      EXPECT_GT(rr.improved_fingers.back(), 0);
      EXPECT_LT(rr.final_step, PlannerOptions().min_step);
    }
  }
}

TEST(PlanGrasp, LiteralConvergenceEndsAfterTheFirstRoundWithAFailure) {
  const TriangleMesh mesh = Sphere(16, 8);
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions o = SmallOptions(5);
  o.paper.convergence = Convergence::kLiteral;
  const PlanResult r = PlanGrasp(surface, model, o);
  for (const RestartResult& rr : r.restarts) {
    ASSERT_EQ(static_cast<int>(rr.improved_fingers.size()), rr.rounds);
    for (int k = 0; k + 1 < rr.rounds; ++k) EXPECT_EQ(rr.improved_fingers[k], o.fingers);
    if (rr.termination == RestartTermination::kNoImprovement) {
      EXPECT_LT(rr.improved_fingers.back(), o.fingers);
    } else {
      EXPECT_EQ(rr.improved_fingers.back(), o.fingers);
      EXPECT_LT(rr.final_step, o.min_step);
    }
  }
}

TEST(PlanGrasp, FingersCrossBetweenCubeFaces) {
  const TriangleMesh mesh = Cube();
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  int crossings = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const PlanResult r = PlanGrasp(surface, model, SmallOptions(seed));
    for (const RestartResult& rr : r.restarts) {
      for (const auto& path : rr.paths) {
        for (size_t k = 1; k < path.size(); ++k) {
          const double dot =
              mesh.face_normals().row(path[k - 1].face).dot(mesh.face_normals().row(path[k].face));
          if (dot < 0.5) ++crossings;  // onto another side of the cube: a 90 degree edge
        }
      }
    }
  }
  EXPECT_GT(crossings, 0);
}

TEST(PlanGrasp, NeverStepsAcrossABoundaryEdge) {
  const TriangleMesh mesh = OpenBox();
  ASSERT_FALSE(mesh.closed());
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const PlanResult r = PlanGrasp(surface, model, SmallOptions(seed));
    for (const RestartResult& rr : r.restarts) {
      for (const auto& path : rr.paths) {
        for (size_t k = 1; k < path.size(); ++k) {
          const int f = path[k - 1].face, g = path[k].face;
          EXPECT_TRUE(f == g || AreNeighbours(mesh, f, g)) << f << " -> " << g;
        }
      }
    }
  }
  // The candidates of a point at the boundary edge never include a face across it.
  Rng rng(1);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (double a1 : {0.0, 0.5, 1.0}) {
      SurfacePoint p{f, a1 * 0.999, 0.0};
      std::vector<SurfacePoint> candidates;
      surface.Candidates(p, 0.5, rng, &candidates);
      for (const SurfacePoint& c : candidates) {
        EXPECT_TRUE(c.face == f || AreNeighbours(mesh, f, c.face));
      }
    }
  }
}

// Everything a result reports, restart by restart, is the same for any thread count.
void ExpectSameResult(const PlanResult& r, const PlanResult& one) {
  EXPECT_EQ(r.q, one.q);
  EXPECT_EQ(r.threshold, one.threshold);
  EXPECT_EQ(r.evaluations, one.evaluations);
  EXPECT_EQ(r.full_evaluations, one.full_evaluations);
  EXPECT_EQ(r.pruned_evaluations, one.pruned_evaluations);
  EXPECT_EQ(r.curve, one.curve);
  EXPECT_EQ(r.message, one.message);
  ASSERT_EQ(r.contacts.size(), one.contacts.size());
  for (size_t i = 0; i < r.contacts.size(); ++i) {
    EXPECT_EQ(r.contacts[i].face, one.contacts[i].face);
    EXPECT_EQ(r.contacts[i].alpha1, one.contacts[i].alpha1);
    EXPECT_EQ(r.contacts[i].alpha2, one.contacts[i].alpha2);
  }
  ASSERT_EQ(r.restarts.size(), one.restarts.size());
  for (size_t k = 0; k < r.restarts.size(); ++k) {
    const RestartResult& a = r.restarts[k];
    const RestartResult& b = one.restarts[k];
    EXPECT_EQ(a.draws, b.draws) << "restart " << k;
    EXPECT_EQ(a.threshold_reached, b.threshold_reached);
    EXPECT_EQ(a.start_q, b.start_q);
    EXPECT_EQ(a.evaluations, b.evaluations);
    EXPECT_EQ(a.full_evaluations, b.full_evaluations);
    EXPECT_EQ(a.q, b.q);
  }
}

TEST(PlanGrasp, SameSeedSameResultForAnyThreadCount) {
  const TriangleMesh mesh = Cube();
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions o = SmallOptions(11);
  o.restarts = 5;
  for (const bool curve : {false, true}) {
    o.record_curve = curve;
    o.threads = 1;
    const PlanResult one = PlanGrasp(surface, model, o);
    for (int threads : {2, 3, 8}) {
      SCOPED_TRACE(std::to_string(threads) + " threads");
      o.threads = threads;
      ExpectSameResult(PlanGrasp(surface, model, o), one);
    }
  }
  o.threads = 1;
  const PlanResult one = PlanGrasp(surface, model, o);
  o.seed = 12;
  const PlanResult other = PlanGrasp(surface, model, o);
  EXPECT_NE(other.contacts[0].alpha1, one.contacts[0].alpha1);
}

// Threads share a restart's search for its start in blocks of draws, and the K phase in blocks of
// grasps. With a Thr that takes hundreds of draws to reach, idle threads join the searches still
// running; every count, the curve and each restart's start are still those of one thread, and Thr
// is still the best of the K grasps one by one (the random sampler's best of the same grasps).
TEST(PlanGrasp, SharedDrawSearchesGiveTheOneThreadResult) {
  const TriangleMesh mesh = Sphere(16, 8);
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions o = SmallOptions(5);
  o.K = 400;
  o.restarts = 3;
  o.record_curve = true;
  const PlanResult one = PlanGrasp(surface, model, o);
  long most = 0;
  for (const RestartResult& r : one.restarts) most = std::max(most, r.draws);
  EXPECT_GT(most, 100) << "no search long enough to be shared";
  EXPECT_EQ(one.threshold, SampleGrasps(surface, model, o, o.K).q);
  // Restart r's start is the first of its stream's draws, one by one, with Q >= Thr.
  for (int r = 0; r < o.restarts; ++r) {
    SCOPED_TRACE("restart " + std::to_string(r));
    Rng rng = StreamRng(o.seed, static_cast<std::uint64_t>(r) + 1);
    long draws = 0;
    std::vector<SurfacePoint> grasp(o.fingers);
    for (double q = -std::numeric_limits<double>::infinity(); q < one.threshold; ++draws) {
      std::vector<Contact> contacts;
      for (auto& p : grasp) {
        p = surface.RandomLocation(rng);
        contacts.push_back(surface.ContactAt(p));
      }
      q = EvaluateQuality(ContactWrenches(contacts, model)).q;
    }
    EXPECT_EQ(one.restarts[r].draws, draws);
    ASSERT_EQ(one.restarts[r].start.size(), grasp.size());
    for (int i = 0; i < o.fingers; ++i) {
      EXPECT_EQ(one.restarts[r].start[i].face, grasp[i].face);
      EXPECT_EQ(one.restarts[r].start[i].alpha1, grasp[i].alpha1);
    }
  }
  for (int threads : {2, 4, 7}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    o.threads = threads;
    ExpectSameResult(PlanGrasp(surface, model, o), one);
  }
}

// A restart whose draws do not reach Thr within max_draws_per_restart starts from its best draw
// and says so, the same on any number of threads; a restart that reaches it starts at Q >= Thr.
TEST(PlanGrasp, DrawSafeguardIsReportedAndThreadIndependent) {
  const TriangleMesh mesh = Sphere(16, 8);
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions o = SmallOptions(3);
  o.K = 3000;  // a Thr that few draws reach
  o.restarts = 6;
  o.max_draws_per_restart = 37;
  const PlanResult one = PlanGrasp(surface, model, o);
  int capped = 0;
  for (const RestartResult& r : one.restarts) {
    if (r.threshold_reached) {
      EXPECT_LE(r.draws, 37);
      EXPECT_GE(r.start_q, one.threshold);
    } else {
      ++capped;
      EXPECT_EQ(r.draws, 37);
      EXPECT_LT(r.start_q, one.threshold);
    }
  }
  EXPECT_GT(capped, 0);
  EXPECT_THAT(one.message, ::testing::StartsWith("no random grasp reached Thr within 37 draws in"));
  EXPECT_EQ(one.termination, PlanTermination::kSafeguardReached);
  EXPECT_THAT(one.BriefReport(), ::testing::EndsWith("; " + one.message));
  for (int threads : {2, 5}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    o.threads = threads;
    ExpectSameResult(PlanGrasp(surface, model, o), one);
  }
}

// The time limit ends a start search between its blocks of draws (the planner calls Expire once
// the limit has passed): the search hands out no more draws and starts the walk from its best draw
// so far, saying that the limit (not the safeguard) ended it. Thr = +infinity: no draw reaches it,
// so without the limit the search would draw until max_draws_per_restart.
TEST(DrawSearch, ExpireEndsTheSearchAtItsBestDrawSoFar) {
  using Search = internal::DrawSearch<SurfacePoint>;
  const TriangleMesh mesh = Sphere(16, 8);
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions o = SmallOptions(3);
  const internal::FreeRules<SurfacePoint> rules;
  internal::GraspEvaluator<SurfacePoint> evaluator(surface, model, o);
  const double inf = std::numeric_limits<double>::infinity();

  // Nothing pending: Expire itself ends the search.
  Search search(0, inf, surface, o, rules);
  search.Start();
  Search::Block block;
  for (int b = 0; b < 3; ++b) {
    ASSERT_TRUE(search.Claim(&block));
    search.Evaluate(&evaluator, &block);
    EXPECT_FALSE(search.Finish(block));
  }
  // Every draw is proved below Thr without its Q (pruned), so the best draw is the last one.
  const std::vector<SurfacePoint> last = block.grasps.back();
  EXPECT_TRUE(search.open());
  EXPECT_TRUE(search.Expire());
  EXPECT_TRUE(search.timed_out());
  EXPECT_FALSE(search.open());
  EXPECT_FALSE(search.Claim(&block));
  EXPECT_EQ(search.result()->draws, 3 * Search::kDrawBlock);
  EXPECT_FALSE(search.result()->threshold_reached);
  ASSERT_EQ(search.start().size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(search.start()[i].face, last[i].face);
    EXPECT_EQ(search.start()[i].alpha1, last[i].alpha1);
  }

  // A block pending when the limit passes: Expire leaves it to that block's Finish.
  Search pending(1, inf, surface, o, rules);
  pending.Start();
  ASSERT_TRUE(pending.Claim(&block));
  EXPECT_FALSE(pending.Expire());
  Search::Block other;
  EXPECT_FALSE(pending.Claim(&other));
  pending.Evaluate(&evaluator, &block);
  EXPECT_TRUE(pending.Finish(block));
  EXPECT_TRUE(pending.timed_out());
  EXPECT_EQ(pending.result()->draws, Search::kDrawBlock);
  EXPECT_EQ(pending.start().size(), 4u);
}

// A finger stopped by max_moves_per_improve is counted in its restart and named in the message;
// without a safeguard the plan ends kCompleted with an empty message.
TEST(PlanGrasp, MoveSafeguardIsReported) {
  const TriangleMesh mesh = Sphere(16, 8);
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions o = SmallOptions(4);
  const PlanResult free = PlanGrasp(surface, model, o);
  EXPECT_EQ(free.termination, PlanTermination::kCompleted);
  EXPECT_EQ(free.message, "");
  for (const RestartResult& r : free.restarts) EXPECT_EQ(r.move_limit_hits, 0);

  o.max_moves_per_improve = 1;
  const PlanResult capped = PlanGrasp(surface, model, o);
  EXPECT_EQ(capped.termination, PlanTermination::kSafeguardReached);
  std::string restarts;
  for (std::size_t r = 0; r < capped.restarts.size(); ++r) {
    // A finger that moved once in a call hit the limit of one move.
    const RestartResult& rr = capped.restarts[r];
    if (rr.move_limit_hits > 0) restarts += " restart " + std::to_string(r);
    EXPECT_LE(rr.move_limit_hits, rr.rounds * o.fingers);
    EXPECT_EQ(rr.move_limit_hits, static_cast<int>(rr.accepted_q.size()) - 1);
  }
  ASSERT_FALSE(restarts.empty());
  EXPECT_EQ(capped.message, "a finger reached max_moves_per_improve (1 moves) in" + restarts);
}

TEST(PlanResult, BriefReportSaysHowItEnded) {
  PlanResult r;
  r.q = 0.379612;
  r.force_closure = true;
  r.evaluations = 2253;
  r.full_evaluations = 198;
  r.seconds = 0.0271;
  r.restarts.resize(3);
  r.restarts[1].termination = RestartTermination::kStepBelowMinimum;
  EXPECT_EQ(r.BriefReport(),
            "q 0.379612 (force closure), 2253 evaluations (198 full), 3 restarts (2 no "
            "improvement, 1 step below minimum), 27.1 ms");
  r.termination = PlanTermination::kSafeguardReached;
  r.message = "what the safeguard did";
  EXPECT_THAT(r.BriefReport(), ::testing::EndsWith("27.1 ms; what the safeguard did"));

  RestartResult rr;
  rr.q = 0.25;
  rr.start_q = -0.125;
  rr.rounds = 3;
  rr.evaluations = 212;
  rr.full_evaluations = 31;
  EXPECT_EQ(rr.BriefReport(),
            "q 0.25 from -0.125, 3 rounds, 212 evaluations (31 full), no improvement");

  SampleResult s;
  s.q = -0.5;
  s.evaluations = 3000;
  s.full_evaluations = 412;
  s.seconds = 0.012;
  EXPECT_EQ(s.BriefReport(),
            "q -0.5 (no force closure), best of 3000 random grasps (412 full), 12.0 ms");
  EXPECT_STREQ(PlanTerminationName(PlanTermination::kSafeguardReached), "safeguard_reached");
  EXPECT_STREQ(RestartTerminationName(RestartTermination::kStepBelowMinimum), "step_below_minimum");
}

// A surface that records where each of Algorithm 2's candidate batches was drawn around.
class RecordingSurface final : public GraspSurface {
 public:
  explicit RecordingSurface(const TriangleMesh& mesh) : inner_(mesh) {}
  int num_elements() const override { return inner_.num_elements(); }
  SurfacePoint RandomLocation(Rng& rng) const override { return inner_.RandomLocation(rng); }
  void Candidates(const SurfacePoint& from, double step, Rng& rng,
                  std::vector<SurfacePoint>* out) const override {
    calls.push_back(from);
    inner_.Candidates(from, step, rng, out);
  }
  Contact ContactAt(const SurfacePoint& location) const override {
    return inner_.ContactAt(location);
  }
  mutable std::vector<SurfacePoint> calls;

 private:
  MeshSurface inner_;
};

bool SameLocation(const SurfacePoint& a, const SurfacePoint& b) {
  return a.face == b.face && a.alpha1 == b.alpha1 && a.alpha2 == b.alpha2;
}

// A fixed finger order: the walk's first candidates are drawn around the first finger's start.
TEST(PlanGrasp, FixedFingerOrderStartsEachWalkWithItsFirstFinger) {
  const TriangleMesh mesh = Sphere(16, 8);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  for (const std::vector<int>& order : {std::vector<int>{3, 0, 1, 2}, {1, 3, 2, 0}}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      RecordingSurface surface(mesh);
      PlannerOptions o = SmallOptions(seed);
      o.restarts = 1;
      o.paper.finger_order = order;
      const PlanResult r = PlanGrasp(surface, model, o);
      ASSERT_FALSE(surface.calls.empty());
      EXPECT_TRUE(SameLocation(surface.calls.front(), r.restarts[0].start[order[0]]));
    }
  }
  PlannerOptions bad;
  bad.paper.finger_order = {0, 1, 1, 3};
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "finger_order must hold distinct fingers of 0..3, got [0, 1, 1, 3]");
  bad.paper.finger_order = {0, 1, 2, 3, 0};
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "finger_order must hold distinct fingers of 0..3, got [0, 1, 2, 3, 0]");
}

// A first finger only: every round starts with it, and the others follow in an order that
// varies from round to round (a random permutation of the rest, from the restart's generator).
TEST(RoundOrder, PutsThePrefixFirstAndPermutesTheRest) {
  Rng rng(7);
  std::set<std::vector<int>> tails;
  for (int round = 0; round < 200; ++round) {
    const std::vector<int> order = internal::RoundOrder({3}, 4, rng);
    ASSERT_EQ(order.size(), 4u);
    EXPECT_EQ(order[0], 3);
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted, (std::vector<int>{0, 1, 2, 3}));
    tails.insert(std::vector<int>(order.begin() + 1, order.end()));
  }
  EXPECT_EQ(tails.size(), 6u);  // all 3! orders of fingers 0, 1, 2 occur
  Rng a(7), b(7);
  EXPECT_EQ(internal::RoundOrder({}, 4, a), internal::RandomPermutation(4, b));
  EXPECT_EQ(internal::RoundOrder({2, 0, 3, 1}, 4, a), (std::vector<int>{2, 0, 3, 1}));
  EXPECT_EQ(a(), b());  // a full order draws nothing
}

// RestartStart::kContinue: every restart after the first walks on from the previous optimum, so
// the restarts' optima never decrease and no draws are needed.
TEST(PlanGrasp, ContinuingRestartsStartFromThePreviousOptimum) {
  const TriangleMesh mesh = Sphere(16, 8);
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions o = SmallOptions(6);
  o.restarts = 4;
  o.paper.restart_start = RestartStart::kContinue;
  const PlanResult one = PlanGrasp(surface, model, o);
  for (int r = 1; r < o.restarts; ++r) {
    const RestartResult& prev = one.restarts[r - 1];
    const RestartResult& cur = one.restarts[r];
    EXPECT_EQ(cur.draws, 0);
    ASSERT_EQ(cur.start.size(), prev.contacts.size());
    for (size_t i = 0; i < cur.start.size(); ++i) {
      EXPECT_TRUE(SameLocation(cur.start[i], prev.contacts[i]));
    }
    EXPECT_EQ(cur.start_q, prev.q);
    EXPECT_GE(cur.q, prev.q);
  }
  o.threads = 2;
  ExpectSameResult(PlanGrasp(surface, model, o), one);
}

// StepScope::kEpisode: S and Best go on from one restart to the next, so a restart that follows
// one whose step fell below min_step cannot move any finger (unless its start is itself above
// Best), and a later restart improves only past the best Q of all before it.
TEST(PlanGrasp, EpisodeStepScopeCarriesSAndBestAcrossRestarts) {
  const TriangleMesh mesh = Sphere(16, 8);
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  int frozen = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    PlannerOptions o = SmallOptions(seed);
    o.restarts = 5;
    o.paper.step_scope = StepScope::kEpisode;
    const PlanResult r = PlanGrasp(surface, model, o);
    double best = r.restarts[0].start_q;
    for (int k = 0; k < o.restarts; ++k) {
      const RestartResult& rr = r.restarts[k];
      // (A start above Best is itself an improvement, line 18, and updates S.)
      if (k > 0 && r.restarts[k - 1].final_step < o.min_step &&
          rr.start_q <= best + o.min_improvement) {
        EXPECT_EQ(rr.accepted_q.size(), 1u);
        EXPECT_EQ(rr.final_step, r.restarts[k - 1].final_step);
        ++frozen;
      }
      // Best only grows over the episode; a restart's improvements count only above it.
      for (int improved : rr.improved_fingers) {
        if (improved > 0) {
          EXPECT_GT(rr.q, best);
        }
      }
      best = std::max(best, rr.q);
    }
    o.threads = 2;
    ExpectSameResult(PlanGrasp(surface, model, o), r);
  }
  EXPECT_GT(frozen, 0);
}

// Each invalid option is named by its field, in the library's words, with the bad value.
TEST(PlannerOptions, IsValidNamesTheFieldAndValue) {
  struct Case {
    void (*set)(PlannerOptions*);
    const char* text;
  };
  const Case cases[] = {
      {[](PlannerOptions* o) { o->fingers = 1; }, "fingers must be at least 2, got 1"},
      {[](PlannerOptions* o) { o->K = 0; }, "K must be at least 1, got 0"},
      {[](PlannerOptions* o) { o->restarts = -3; }, "restarts must be at least 1, got -3"},
      {[](PlannerOptions* o) { o->initial_step = 0.0; }, "initial_step must be in (0, 1], got 0"},
      {[](PlannerOptions* o) { o->initial_step = o->max_step = 1e-300; },
       "min_step must be in [0, initial_step = 1e-300], got 0.01"},
      {[](PlannerOptions* o) { o->initial_step = o->max_step = 1.5; },
       "initial_step must be in (0, 1], got 1.5"},
      {[](PlannerOptions* o) { o->max_step = 0.25; },
       "max_step must be in [initial_step, 1], got 0.25"},
      {[](PlannerOptions* o) { o->max_step = 1e300; },
       "max_step must be in [initial_step, 1], got 1.0000000000000001e+300"},
      {[](PlannerOptions* o) { o->min_step = -1e-3; },
       "min_step must be in [0, initial_step = 0.5], got -0.001"},
      {[](PlannerOptions* o) { o->min_step = 1e300; },
       "min_step must be in [0, initial_step = 0.5], got 1.0000000000000001e+300"},
      {[](PlannerOptions* o) { o->min_improvement = std::nan(""); },
       "min_improvement must be non-negative and finite, got nan"},
      {[](PlannerOptions* o) { o->max_draws_per_restart = 0; },
       "max_draws_per_restart must be at least 1, got 0"},
      {[](PlannerOptions* o) { o->max_moves_per_improve = 0; },
       "max_moves_per_improve must be at least 1, got 0"},
      {[](PlannerOptions* o) { o->threads = -1; }, "threads must be non-negative, got -1"},
      {[](PlannerOptions* o) { o->polish_options.best_restarts = -1; },
       "polish_options.best_restarts must be non-negative (0: every restart), got -1"},
      {[](PlannerOptions* o) {
         o->polish_options.best_restarts = 2;
         o->polish_options.screen_steps = -1;
       },
       "polish_options.screen_steps must be non-negative (0: rank by the walks' Q), got -1"},
      {[](PlannerOptions* o) { o->polish_options.screen_steps = 4; },
       "polish_options.screen_steps needs best_restarts > 0 (with every restart polished there is "
       "nothing to rank), got screen_steps 4"},
  };
  EXPECT_TRUE(PlannerOptions().IsValid(nullptr));
  for (const Case& c : cases) {
    PlannerOptions o;
    c.set(&o);
    std::string error;
    EXPECT_FALSE(o.IsValid(&error));
    EXPECT_EQ(error, c.text);
  }
}

void ExpectSamePaths(const PlanResult& a, const PlanResult& b) {
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.evaluations, b.evaluations);
  ASSERT_EQ(a.restarts.size(), b.restarts.size());
  for (size_t r = 0; r < a.restarts.size(); ++r) {
    const auto& pa = a.restarts[r].paths;
    const auto& pb = b.restarts[r].paths;
    ASSERT_EQ(pa.size(), pb.size());
    for (size_t i = 0; i < pa.size(); ++i) {
      ASSERT_EQ(pa[i].size(), pb[i].size()) << "restart " << r << " finger " << i;
      for (size_t k = 0; k < pa[i].size(); ++k) {
        EXPECT_EQ(pa[i][k].face, pb[i][k].face);
        EXPECT_EQ(pa[i][k].alpha1, pb[i][k].alpha1);
        EXPECT_EQ(pa[i][k].alpha2, pb[i][k].alpha2);
      }
    }
  }
}

// Pruning evaluates candidates in the order of their upper bounds (in the paper's order when the
// curve is recorded); neither may change a move.
TEST(PlanGrasp, PruningNeverChangesThePath) {
  const TriangleMesh mesh = Sphere(16, 8);
  const MeshSurface surface(mesh);
  long pruned_in_order = 0, pruned_by_bound = 0;
  for (const double mu : {0.5, 1.0}) {
    const GraspModel model = MeshGraspModel(mesh, mu, 8);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      PlannerOptions o = SmallOptions(seed);
      o.record_curve = true;
      o.prune = false;
      const PlanResult full = PlanGrasp(surface, model, o);
      o.prune = true;
      const PlanResult in_order = PlanGrasp(surface, model, o);
      o.record_curve = false;
      const PlanResult by_bound = PlanGrasp(surface, model, o);
      EXPECT_EQ(full.pruned_evaluations, 0);
      EXPECT_GT(in_order.pruned_evaluations, 0);
      EXPECT_EQ(in_order.curve, full.curve);
      ExpectSamePaths(in_order, full);
      ExpectSamePaths(by_bound, full);
      pruned_in_order += in_order.pruned_evaluations;
      pruned_by_bound += by_bound.pruned_evaluations;
    }
  }
  // Taking the candidates by their bounds dismisses more of them without a hull.
  EXPECT_GT(pruned_by_bound, pruned_in_order);
}

TEST(PlanGrasp, RunsWithTwoToSixFingers) {
  const TriangleMesh mesh = Sphere(16, 8);
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  for (int n = 2; n <= 6; ++n) {
    PlannerOptions o = SmallOptions(2);
    o.fingers = n;
    o.K = 10;
    o.restarts = 2;
    const PlanResult r = PlanGrasp(surface, model, o);
    EXPECT_EQ(static_cast<int>(r.contacts.size()), n);
    EXPECT_EQ(static_cast<int>(r.triangles_visited.size()), n);
    EXPECT_TRUE(std::isfinite(r.q));
    if (n == 2) {
      EXPECT_LE(r.q, 0.0);  // two hard fingers cannot resist every wrench
    }
    if (n >= 4) {
      EXPECT_TRUE(r.force_closure);
    }
  }
}

TEST(PlanGrasp, RejectsBadOptions) {
  const TriangleMesh mesh = Cube();
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions o = SmallOptions(1);
  o.fingers = 1;
  EXPECT_THAT([&] { PlanGrasp(surface, model, o); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("fingers must be at least 2")));
  o = SmallOptions(1);
  o.restarts = 0;
  EXPECT_THAT(
      [&] { PlanGrasp(surface, model, o); },
      testing::ThrowsMessage<InputError>(testing::HasSubstr("restarts must be at least 1")));
}

TEST(SampleGrasps, CurveNeverDecreasesAndStartsLikeThePlanner) {
  const TriangleMesh mesh = Cube();
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions o = SmallOptions(4);
  o.record_curve = true;
  const SampleResult s = SampleGrasps(surface, model, o, 300);
  ASSERT_EQ(s.curve.size(), 300u);
  for (size_t k = 1; k < s.curve.size(); ++k) EXPECT_GE(s.curve[k], s.curve[k - 1]);
  EXPECT_EQ(s.curve.back(), s.q);
  const PlanResult p = PlanGrasp(surface, model, o);
  ASSERT_GE(p.curve.size(), static_cast<size_t>(o.K));
  for (int k = 0; k < o.K; ++k) EXPECT_EQ(p.curve[k], s.curve[k]) << k;
  EXPECT_EQ(p.curve[o.K - 1], p.threshold);
}

// The paper's Sec. V-A claim on simple objects: at the same number of evaluations the planner's
// mean Q beats the random sampler's. The margin is several times the spread seen over seeds.
TEST(SampleGrasps, PlannerBeatsRandomSamplingAtEqualEvaluations) {
  for (const TriangleMesh& mesh : {Cube(), Sphere(16, 8)}) {
    const MeshSurface surface(mesh);
    const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
    double planner = 0.0, sampler = 0.0;
    const int episodes = 4;
    for (int e = 0; e < episodes; ++e) {
      PlannerOptions o = SmallOptions(100 + e);
      o.restarts = 4;
      const PlanResult p = PlanGrasp(surface, model, o);
      const SampleResult s = SampleGrasps(surface, model, o, p.evaluations);
      planner += p.q / episodes;
      sampler += s.q / episodes;
    }
    EXPECT_GT(planner, sampler + 0.02) << "planner " << planner << " sampler " << sampler;
  }
}

}  // namespace
}  // namespace trigrasp
