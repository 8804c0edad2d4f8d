#include "trigrasp/quality/fast_quality.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "combinations.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/quality/internal/fast_evaluation.h"
#include "trigrasp/quality/internal/support.h"
#include "trigrasp/quality/internal/validate_input.h"
#include "trigrasp/quality/min_norm_point.h"
#include "trigrasp/quality/qhull_quality.h"
#include "trigrasp/quality/quality.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

constexpr double kAgree = 1e-9;

Eigen::Vector3d RandomUnit(Rng& rng) {
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) v(k) = StandardNormal(rng);  // sequenced: the same on any compiler
  return v.normalized();
}

// A contact on the unit sphere (outward normal = position) or on the cube [-1, 1]^3.
Contact RandomContact(Rng& rng, bool cube) {
  Contact c;
  if (!cube) {
    c.p = RandomUnit(rng);
    c.n_out = c.p;
    return c;
  }
  const int axis = UniformInt(rng, 3);
  const double side = UniformInt(rng, 2) == 0 ? -1.0 : 1.0;
  for (int k = 0; k < 3; ++k) c.p(k) = 2.0 * Uniform01(rng) - 1.0;
  c.p(axis) = side;
  c.n_out = Eigen::Vector3d::Zero();
  c.n_out(axis) = side;
  return c;
}

Wrenches RandomGrasp(Rng& rng, int contacts, int edges, bool cube) {
  std::vector<Contact> cs;
  for (int i = 0; i < contacts; ++i) cs.push_back(RandomContact(rng, cube));
  GraspModel model;
  model.mu = 0.2 + 0.8 * Uniform01(rng);
  model.cone_edges = edges;
  return ContactWrenches(cs, model);
}

QualityResult Reference(const Wrenches& W, Metric metric = Metric::kL1, int group_size = 8) {
  QualityOptions options;
  options.evaluator = Evaluator::kQhull;
  options.metric = metric;
  options.group_size = group_size;
  return EvaluateQuality(W, options);
}

// restarted: the fast evaluator may answer on a path it restarted (QualityFallback::kRestarted).
void ExpectAgrees(const Wrenches& W, const QualityResult& fast, const QualityResult& ref,
                  bool restarted = false) {
  ASSERT_TRUE(std::isfinite(fast.q)) << fast.degeneracy;
  EXPECT_NEAR(fast.q, ref.q, kAgree)
      << "N = " << W.cols() << ", fast: " << fast.degeneracy << ", qhull: " << ref.degeneracy;
  EXPECT_EQ(fast.force_closure, fast.q > 0.0);
  // The seeded sets are all answered by the polytope search itself, without the reference.
  EXPECT_EQ(fast.evaluator, Evaluator::kFast) << fast.degeneracy;
  if (restarted) {
    // Its first path or a restarted one, and the degeneracy says which: a restart, and where from.
    EXPECT_THAT(fast.fallback, testing::AnyOf(QualityFallback::kNone, QualityFallback::kRestarted))
        << fast.degeneracy;
    EXPECT_EQ(fast.fallback == QualityFallback::kRestarted,
              fast.degeneracy.rfind("fast evaluator restarted from ", 0) == 0)
        << fast.degeneracy;
  } else {
    EXPECT_EQ(fast.fallback, QualityFallback::kNone) << fast.degeneracy;
  }
  EXPECT_EQ(ref.fallback, QualityFallback::kNone);
  EXPECT_FALSE(fast.below_cutoff);
  if (fast.has_facet) {
    // u . w <= offset on the hull, with equality attained, and the offset is Q.
    EXPECT_NEAR(fast.facet_normal.norm(), 1.0, 1e-12);
    const double support = internal::SupportValue(W, fast.facet_normal, Metric::kL1, 8);
    EXPECT_NEAR(support, fast.facet_offset, 1e-9);
    EXPECT_NEAR(fast.facet_offset, fast.q, 1e-9);
  }
  // When the columns at the facet's vertices are given, they lie on its plane and are distinct.
  std::array<int, 6> columns;
  internal::FastQualityWithFacet(W, {}, &columns);
  if (columns[0] >= 0) {
    ASSERT_TRUE(fast.has_facet);
    for (int k = 0; k < 6; ++k) {
      const int c = columns[k];
      ASSERT_GE(c, 0);
      ASSERT_LT(c, W.cols());
      EXPECT_NEAR(fast.facet_normal.dot(W.col(c)), fast.facet_offset, 1e-9);
      for (int j = 0; j < k; ++j) EXPECT_NE(columns[j], c);
    }
  }
}

TEST(FastQuality, AgreesWithQhullOnRandomSphereAndCubeGrasps) {
  Rng rng = StreamRng(6, 1);
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 900; ++trial) {
    const int contacts = 2 + trial % 4;
    const int edges = contacts >= 4 ? 3 + UniformInt(rng, 5) : 3 + UniformInt(rng, 14);
    const Wrenches W = RandomGrasp(rng, contacts, edges, trial % 2 == 1);
    const QualityResult ref = Reference(W);
    const QualityResult fast = FastQuality(W);
    ExpectAgrees(W, fast, ref);
    // Interior L1 answers name the six columns of the nearest facet (the planner follows them).
    if (fast.q > 0.0) {
      std::array<int, 6> columns;
      internal::FastQualityWithFacet(W, {}, &columns);
      EXPECT_GE(columns[0], 0);
    }
    (ref.q > 0 ? inside : outside) += 1;
  }
  // The seeded sample covers both sides of force closure.
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 100);
}

TEST(FastQuality, AgreesWithQhullOnRandomPointSets) {
  Rng rng = StreamRng(6, 2);
  for (int trial = 0; trial < 1000; ++trial) {
    const int n = 7 + UniformInt(rng, 20);
    Wrenches W(6, n);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 6; ++k) W(k, i) = StandardNormal(rng);
    }
    // Shift some sets away from the origin so that they miss it or barely contain it.
    Wrench shift;
    for (int k = 0; k < 6; ++k) shift(k) = StandardNormal(rng);
    W.colwise() += (0.6 * (trial % 5)) * shift.normalized();
    ExpectAgrees(W, FastQuality(W), Reference(W));
  }
}

// The cube of half-size 0.025 whose corner grasps are the optimum (mu 1, m 8).
GraspModel CornerCubeModel() {
  Eigen::MatrixX3d V(8, 3);
  V << -1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1, -1, -1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1;
  V *= 0.025;
  Eigen::MatrixX3i F(12, 3);
  F << 0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 2, 3, 7, 2, 7, 6, 1, 2, 6, 1, 6, 5, 0,
      4, 7, 0, 7, 3;
  return MeshGraspModel(TriangleMesh(V, F), 1.0, 8);
}

// A grasp an optimiser drove to four corners of that cube: the
// nearest facet's vertices lie in a lower-dimensional flat, and re-solving its plane from them
// once gave another plane through them, Q = 1.0 against qhull's 0.649216.
TEST(FastQuality, ADegenerateNearestFacetKeepsTheCertifiedPlane) {
  const GraspModel model = CornerCubeModel();
  const std::vector<Contact> contacts = {
      {{-0.024999966797584025, -0.024999966915548157, 0.025}, {0.0, 0.0, 1.0}},
      {{0.024999966882367268, -0.024999966965553237, -0.025}, {0.0, 0.0, -1.0}},
      {{-0.024999966945862956, 0.024999966913257773, -0.025}, {0.0, 0.0, -1.0}},
      {{0.024999966976254735, 0.024999967007295273, 0.025}, {0.0, 0.0, 1.0}}};
  const Wrenches W = ContactWrenches(contacts, model);
  const QualityResult ref = Reference(W);
  EXPECT_NEAR(ref.q, 0.649216, 1e-6);
  ExpectAgrees(W, FastQuality(W), ref);
}

TEST(FastQuality, TwelveUnitWrenchesGiveOneOverSqrtSix) {
  Wrenches W(6, 12);
  W << Eigen::Matrix<double, 6, 6>::Identity(), -Eigen::Matrix<double, 6, 6>::Identity();
  const QualityResult fast = FastQuality(W);
  EXPECT_NEAR(fast.q, 1.0 / std::sqrt(6.0), 1e-14);
  EXPECT_TRUE(fast.force_closure);
  EXPECT_TRUE(fast.has_facet);
  EXPECT_NEAR(fast.facet_normal.cwiseAbs().minCoeff(), 1.0 / std::sqrt(6.0), 1e-14);
}

TEST(FastQuality, RegularSimplexShiftedOutsideGivesMinusTheDistance) {
  // The 7 vertices of a regular simplex centred at the origin (circumradius 1): inradius 1/6.
  Eigen::Matrix<double, 7, 7> centred =
      Eigen::Matrix<double, 7, 7>::Identity() - Eigen::Matrix<double, 7, 7>::Constant(1.0 / 7.0);
  Eigen::JacobiSVD<Eigen::Matrix<double, 7, 7>> svd(centred, Eigen::ComputeFullU);
  Wrenches W = (svd.matrixU().leftCols<6>().transpose() * centred);
  W /= W.col(0).norm();
  EXPECT_NEAR(FastQuality(W).q, 1.0 / 6.0, 1e-12);
  // Push it along the inward normal of vertex 0's opposite facet: the facet moves to distance 1.
  const Wrench toward = W.col(0).normalized();
  Wrenches shifted = W;
  shifted.colwise() += (1.0 / 6.0 + 1.0) * toward;
  const QualityResult far = FastQuality(shifted);
  EXPECT_NEAR(far.q, -1.0, 1e-12);
  EXPECT_TRUE(far.has_facet);
  EXPECT_NEAR(far.facet_offset, -1.0, 1e-12);
  EXPECT_NEAR(far.facet_normal.dot(toward), -1.0, 1e-12);
}

TEST(FastQuality, DegenerateSets) {
  Rng rng = StreamRng(6, 3);
  for (int trial = 0; trial < 60; ++trial) {
    Wrenches W = RandomGrasp(rng, 3 + trial % 2, 3 + trial % 5, trial % 2 == 0);
    std::vector<Wrenches> cases;
    // Every wrench twice.
    Wrenches twice(6, 2 * W.cols());
    twice << W, W;
    cases.push_back(twice);
    // Projected on a hyperplane through the origin: rank 5, Q = 0 or minus the distance.
    Wrench u;
    for (int k = 0; k < 6; ++k) u(k) = StandardNormal(rng);
    u.normalize();
    cases.push_back(W - u * (u.transpose() * W));
    // Translated so that the origin lies on the nearest facet (from the reference).
    const QualityResult ref = Reference(W);
    if (ref.has_facet) {
      cases.push_back(W.colwise() - ref.facet_offset * ref.facet_normal);
    }
    for (const Wrenches& D : cases) ExpectAgrees(D, FastQuality(D), Reference(D));
  }
}

TEST(FastQuality, OriginOnAFacetOfACubeGivesZero) {
  Wrenches W(6, 64);
  for (int c = 0; c < 64; ++c) {
    for (int k = 0; k < 6; ++k) W(k, c) = (c >> k) & 1 ? 1.0 : -1.0;
  }
  W.row(0).array() += 1.0;  // [0, 2] x [-1, 1]^5
  const QualityResult fast = FastQuality(W);
  EXPECT_EQ(fast.q, 0.0);
  EXPECT_FALSE(fast.force_closure);
  W.row(0).array() += 0.25;
  EXPECT_NEAR(FastQuality(W).q, -0.25, 1e-13);
  W.row(0).array() -= 0.5;
  EXPECT_NEAR(FastQuality(W).q, 0.25, 1e-13);
}

TEST(FastQuality, LinfAgreesWithTheEnumeratedMinkowskiSum) {
  Rng rng = StreamRng(6, 4);
  for (int trial = 0; trial < 120; ++trial) {
    const int contacts = 2 + trial % 2;
    const int edges = 3 + UniformInt(rng, contacts == 2 ? 8 : 3);
    const Wrenches W = RandomGrasp(rng, contacts, edges, trial % 4 >= 2);
    QualityOptions options;
    options.metric = Metric::kLinf;
    options.group_size = edges;
    const QualityResult fast = FastQuality(W, options);
    const QualityResult ref = Reference(W, Metric::kLinf, edges);
    ASSERT_TRUE(std::isfinite(fast.q));
    EXPECT_NEAR(fast.q, ref.q, kAgree) << fast.degeneracy << " / " << ref.degeneracy;
  }
}

TEST(FastQuality, CutoffGivesAnUpperBoundOrTheExactResult) {
  Rng rng = StreamRng(6, 5);
  int pruned = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Wrenches W = RandomGrasp(rng, 3 + trial % 2, 8, trial % 3 == 0);
    const QualityResult exact = FastQuality(W);
    for (const double cutoff : {-0.5, -0.1, -0.01, 0.0, 0.01, 0.05, 0.2}) {
      QualityOptions options;
      options.cutoff = cutoff;
      const QualityResult r = FastQuality(W, options);
      if (r.below_cutoff) {
        ++pruned;
        EXPECT_LT(r.q, cutoff);
        EXPECT_GE(r.q, exact.q - 1e-12);
        EXPECT_FALSE(r.force_closure);
        EXPECT_FALSE(r.has_facet);
      } else {
        EXPECT_EQ(r.q, exact.q);
        EXPECT_EQ(r.has_facet, exact.has_facet);
        EXPECT_EQ(r.facet_offset, exact.facet_offset);
        EXPECT_EQ(r.facet_normal, exact.facet_normal);
        EXPECT_EQ(r.iterations, exact.iterations);
        EXPECT_EQ(r.facets, exact.facets);
        EXPECT_EQ(r.degeneracy, exact.degeneracy);
      }
      if (exact.q >= cutoff) {
        EXPECT_FALSE(r.below_cutoff);
      }
    }
  }
  EXPECT_GT(pruned, 300);
}

TEST(FastQuality, AllZeroWrenchesAreLowerDimensionalWithTheOriginInside) {
  const QualityResult r = FastQuality(Wrenches::Zero(6, 5));
  EXPECT_EQ(r.q, 0.0);
  EXPECT_FALSE(r.force_closure);
  EXPECT_FALSE(r.has_facet);
}

// 24 points spread over [-1, 1)^5 and only `thickness` thick in the sixth coordinate, the origin
// inside: on such a slab the fast evaluator decides visibility and optimality within rounding.
// Uniform01 is exact in any standard library, so each set is the same everywhere.
Wrenches ThinSlab(std::uint64_t seed, double thickness) {
  Rng rng = StreamRng(seed, 1);
  Wrenches W(6, 24);
  for (int i = 0; i < 24; ++i) {
    for (int k = 0; k < 6; ++k) W(k, i) = 2.0 * Uniform01(rng) - 1.0;
    W(5, i) *= thickness;
  }
  return W;
}

// On this slab a new vertex sees, above the strict threshold, a set of facets whose horizon is
// not a closed ridge cycle; this once made the search give up and the reference answer. The set
// taken again at a looser threshold closes, and the first path answers.
TEST(FastQuality, ALooserVisibleSetClosesAnOpenHorizon) {
  const Wrenches W = ThinSlab(27517, 3e-9);
  const QualityResult ref = Reference(W);
  ASSERT_GT(ref.q, 0.0);  // a genuine interior case for qhull, not a lower-dimensional one
  const QualityResult fast = FastQuality(W);
  EXPECT_EQ(fast.fallback, QualityFallback::kNone) << fast.degeneracy;
  EXPECT_EQ(fast.evaluator, Evaluator::kFast);
  EXPECT_TRUE(fast.degeneracy.empty()) << fast.degeneracy;
  ExpectAgrees(W, fast, ref);
}

// Four contacts within 2.5e-9 of the cube corners of the optimal tetrahedral grasp, where the
// polish ends (PolishGrasp.ReachesTheCubesSymmetricTetrahedralGrasp): the hull is a tie of many
// facets, and on some of these grasps the first path meets a degeneracy it cannot resolve. The
// search from another direction answers each of them exactly, without the reference.
TEST(FastQuality, RestartsFromAnotherDirectionAfterADegeneracy) {
  const GraspModel model = CornerCubeModel();
  const double x[4] = {-1, 1, -1, 1}, y[4] = {-1, -1, 1, 1}, z[4] = {1, -1, -1, 1};
  int restarted = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Rng rng = StreamRng(seed, 7);
    std::vector<Contact> contacts;
    for (int i = 0; i < 4; ++i) {
      const double inset_x = 2.5e-9 * Uniform01(rng);
      const double inset_y = 2.5e-9 * Uniform01(rng);
      contacts.push_back(
          {{x[i] * (0.025 - inset_x), y[i] * (0.025 - inset_y), z[i] * 0.025}, {0.0, 0.0, z[i]}});
    }
    const Wrenches W = ContactWrenches(contacts, model);
    const QualityResult fast = FastQuality(W);
    const QualityResult ref = Reference(W);
    EXPECT_NEAR(ref.q, 0.649216, 1e-6);
    ExpectAgrees(W, fast, ref, /*restarted=*/true);
    if (fast.fallback == QualityFallback::kRestarted) {
      ++restarted;
      EXPECT_EQ(fast.evaluator, Evaluator::kFast);
      EXPECT_THAT(fast.degeneracy, testing::StartsWith("fast evaluator restarted from "));
    }
    if (seed == 36) {
      EXPECT_EQ(fast.BriefReport(),
                "q 0.649216 (force closure), fast (restarted), 44 support queries, 1080 facets; "
                "fast evaluator restarted from +e0 (horizon is not a closed ridge cycle)");
    }
  }
  EXPECT_GT(restarted, 0);  // what this test is about
}

// On this thicker slab Wolfe's search does not settle within its iteration limit from any of the
// 13 first directions, and the reference answers.
TEST(FastQuality, FallsBackToQhullWhenEveryPathMeetsADegeneracy) {
  const Wrenches W = ThinSlab(27508, 1e-8);
  const QualityResult ref = Reference(W);
  ASSERT_GT(ref.q, 0.0);
  for (const double cutoff : {-std::numeric_limits<double>::infinity(), 0.0}) {
    QualityOptions options;
    options.cutoff = cutoff;
    const QualityResult fast = FastQuality(W, options);
    EXPECT_EQ(fast.fallback, QualityFallback::kQhull);
    EXPECT_EQ(fast.evaluator, Evaluator::kQhull);
    // The reference's exact answer, whatever the cutoff.
    EXPECT_EQ(fast.q, ref.q);
    EXPECT_TRUE(fast.force_closure);
    EXPECT_FALSE(fast.below_cutoff);
    EXPECT_EQ(fast.facet_normal, ref.facet_normal);
    EXPECT_EQ(fast.facets, ref.facets);
    EXPECT_GT(fast.iterations, ref.iterations);  // the fast search's queries are counted too
    EXPECT_EQ(fast.degeneracy,
              "fast evaluator fell back to qhull (minimum-norm point did not terminate)");
  }
  std::array<int, 6> columns = {0, 0, 0, 0, 0, 0};
  EXPECT_EQ(internal::FastQualityWithFacet(W, {}, &columns).fallback, QualityFallback::kQhull);
  // The reference answered: no polytope facet to follow.
  EXPECT_EQ(columns, (std::array<int, 6>{-1, -1, -1, -1, -1, -1}));
  EXPECT_EQ(EvaluateQuality(W).BriefReport(),
            "q 3.53549e-09 (force closure), qhull (fallback), 13014 support queries and qhull "
            "attempts, 492 facets; fast evaluator fell back to qhull (minimum-norm point did not "
            "terminate)");
  // A fallback the reference refuses says so, in both evaluators' words.
  QualityOptions few;
  few.max_hull_points = 16;
  EXPECT_THAT([&] { FastQuality(W, few); },
              testing::ThrowsMessage<InputError>(
                  "the fast evaluator met a degeneracy on every path (minimum-norm point did not "
                  "terminate) and its qhull fallback refuses: the qhull reference takes at most "
                  "max_hull_points = 16 wrenches, got 24"));
}

TEST(QualityResult, BriefReportSaysHowItEnded) {
  Wrenches W(6, 12);
  W << Eigen::Matrix<double, 6, 6>::Identity(), -Eigen::Matrix<double, 6, 6>::Identity();
  EXPECT_EQ(FastQuality(W).BriefReport(),
            "q 0.408248 (force closure), fast, 18 support queries, 95 facets");
  QualityOptions reference;
  reference.evaluator = Evaluator::kQhull;
  EXPECT_EQ(EvaluateQuality(W, reference).BriefReport(),
            "q 0.408248 (force closure), qhull, 1 qhull attempt, 64 facets");
  QualityOptions cutoff;
  cutoff.cutoff = 2.0;  // the first support value, 1, is below it
  EXPECT_EQ(FastQuality(W, cutoff).BriefReport(),
            "q <= 1 (below the cutoff), fast, 1 support query, 0 facets");
  W.row(0).array() += 2.0;  // the origin is outside, at distance 1
  EXPECT_EQ(FastQuality(W).BriefReport(),
            "q -1 (not in force closure), fast, 2 support queries, 0 facets");
  EXPECT_EQ(FastQuality(Wrenches::Zero(6, 3)).BriefReport(),
            "q 0 (not in force closure), fast, 0 support queries, 0 facets; lower-dimensional "
            "hull (rank 0)");
  W.row(0).setZero();  // flat in the first coordinate, the origin in the flat hull
  EXPECT_EQ(FastQuality(W).BriefReport(),
            "q 0 (not in force closure), fast, 3 support queries, 0 facets; lower-dimensional "
            "hull (rank < 6)");
  EXPECT_EQ(EvaluateQuality(W, reference).BriefReport(),
            "q 0 (not in force closure), qhull, 0 qhull attempts, 0 facets; lower-dimensional "
            "hull (rank 5)");
}

TEST(FastQualityWithFacet, GivesFastQualitysResultAndTheNearestFacetsColumns) {
  Rng rng = StreamRng(6, 7);
  int with_columns = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Wrenches W = RandomGrasp(rng, 3 + trial % 3, 4 + trial % 5, trial % 2 == 1);
    QualityOptions options;
    options.metric = trial % 4 == 3 ? Metric::kLinf : Metric::kL1;
    options.group_size = 4 + trial % 5;
    const QualityResult checked = FastQuality(W, options);
    std::array<int, 6> columns = {-7, -7, -7, -7, -7, -7};  // overwritten in every case
    const QualityResult r = internal::FastQualityWithFacet(W, options, &columns);
    EXPECT_EQ(r.q, checked.q);
    EXPECT_EQ(r.facet_normal, checked.facet_normal);
    EXPECT_EQ(r.iterations, checked.iterations);
    EXPECT_NE(columns[0], -7);
    if (options.metric == Metric::kL1 && r.q > 0.0) {
      // Interior: the six columns are distinct and on the facet's plane (ExpectAgrees).
      ASSERT_GE(columns[0], 0);
      ExpectAgrees(W, r, Reference(W));
      ++with_columns;
    } else if (options.metric == Metric::kLinf || r.q < 0.0) {
      // L-infinity (a vertex is a sum of columns) or outside: unknown.
      EXPECT_EQ(columns, (std::array<int, 6>{-1, -1, -1, -1, -1, -1}));
    }
  }
  EXPECT_GT(with_columns, 20);
}

TEST(FastQualityWithFacetDeathTest, UncheckedInputIsTheCallersInvariant) {
  // No validation, but a layout that would read outside W or loop forever aborts.
  EXPECT_DEATH(internal::FastQualityWithFacet(Wrenches(6, 0), {}, nullptr),
               "needs input that ValidateQualityInput accepts");
  QualityOptions linf;
  linf.metric = Metric::kLinf;
  linf.group_size = 0;
  EXPECT_DEATH(internal::FastQualityWithFacet(Wrenches::Ones(6, 8), linf, nullptr),
               "needs input that ValidateQualityInput accepts");
}

// The scaled copies are this thread's reusable buffers: scaled sets alive at once each keep
// their own, and a buffer given back serves the next set of another size.
TEST(UnitScaled, NestedScaledSetsKeepTheirOwnCopies) {
  Rng rng = StreamRng(6, 9);
  const Wrenches a = 3.0 * RandomGrasp(rng, 4, 8, false);     // entries up to 3 sqrt(2): 2^-3
  const Wrenches b = 0.01 * RandomGrasp(rng, 3, 5, true);     // 2^7
  const Wrenches c = 1000.0 * RandomGrasp(rng, 5, 6, false);  // 2^-11
  const internal::UnitScaled outer(a);
  {
    const internal::UnitScaled inner(b);
    EXPECT_EQ(inner.wrenches(), std::ldexp(1.0, -inner.exponent()) * b);
    EXPECT_EQ(outer.wrenches(), std::ldexp(1.0, -outer.exponent()) * a);
  }
  const internal::UnitScaled next(c);
  EXPECT_EQ(next.wrenches(), std::ldexp(1.0, -next.exponent()) * c);
  EXPECT_EQ(outer.wrenches(), std::ldexp(1.0, -outer.exponent()) * a);
  for (const internal::UnitScaled* unit : {&outer, &next}) {
    EXPECT_NE(unit->exponent(), 0);  // a copy, not the input itself
    EXPECT_GE(unit->wrenches().cwiseAbs().maxCoeff(), 0.5);
    EXPECT_LT(unit->wrenches().cwiseAbs().maxCoeff(), 1.0);
  }
}

TEST(FastQuality, RejectsBadInputInTheWordsOfEvaluateQuality) {
  EXPECT_THAT([] { FastQuality(Wrenches(6, 0)); },
              testing::ThrowsMessage<InputError>("no wrenches (N = 0)"));
  Wrenches W = Wrenches::Ones(6, 8);
  W(3, 5) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { FastQuality(W); },
              testing::ThrowsMessage<InputError>("wrench 5 entry 3 is not finite"));
  QualityOptions options;
  options.metric = Metric::kLinf;
  options.group_size = 3;
  EXPECT_THAT([&] { FastQuality(Wrenches::Ones(6, 8), options); },
              testing::ThrowsMessage<InputError>("the L-infinity metric needs whole contacts: 8 "
                                                 "wrenches are not a multiple of group_size 3"));
  options.group_size = -2;
  EXPECT_THAT([&] { FastQuality(Wrenches::Ones(6, 8), options); },
              testing::ThrowsMessage<InputError>("group_size must be at least 1, got -2"));
  // The same words through EvaluateQuality, which checks once and calls the unchecked evaluator.
  EXPECT_THAT([&] { EvaluateQuality(W); },
              testing::ThrowsMessage<InputError>("wrench 5 entry 3 is not finite"));
  // The fast evaluator never enumerates the Minkowski sum: max_linf_points does not apply.
  options.group_size = 8;
  options.max_linf_points = 1;
  Rng rng = StreamRng(6, 6);
  const Wrenches grasp = RandomGrasp(rng, 4, 8, false);
  EXPECT_TRUE(std::isfinite(FastQuality(grasp, options).q));
}

// Every facet of the hull, by brute force: each 6-subset of the points that spans a hyperplane
// with every point on one side; distinct hyperplanes by normal, outward (offset > 0 when the
// origin is inside), with the distance from the origin to the facet itself (the minimum-norm
// point of its points), which is the offset when the plane's nearest point lies on the facet.
struct BruteFacet {
  Wrench normal;
  double offset;
  double distance;
};
std::vector<BruteFacet> AllFacets(const Wrenches& W) {
  const int n = static_cast<int>(W.cols());
  std::vector<BruteFacet> facets;
  testing_combinations::ForEachSubset(n, 6, [&](const std::vector<int>& pick) {
    Eigen::Matrix<double, 5, 6> D;
    for (int j = 1; j < 6; ++j) D.row(j - 1) = (W.col(pick[j]) - W.col(pick[0])).transpose();
    const Eigen::FullPivLU<Eigen::Matrix<double, 5, 6>> lu(D);
    if (lu.rank() < 5) return;
    Wrench u = lu.kernel().col(0).normalized();
    double b = u.dot(W.col(pick[0]));
    if (b < 0) u = -u, b = -b;
    const double top = (u.transpose() * W).maxCoeff();
    if (top > b + 1e-9) return;  // points beyond: not a supporting hyperplane
    for (const auto& f : facets) {
      if (f.normal.dot(u) > 1.0 - 1e-9) return;
    }
    std::vector<int> on;
    for (int k = 0; k < n; ++k) {
      if (u.dot(W.col(k)) >= b - 1e-9) on.push_back(k);
    }
    Eigen::Matrix<double, 6, Eigen::Dynamic> P(6, on.size());
    for (std::size_t j = 0; j < on.size(); ++j) P.col(j) = W.col(on[j]);
    facets.push_back({u, b, MinNormPoint(P).distance});
  });
  return facets;
}

// The facets the search finds near the nearest one are facets of the hull (brute force over every
// 6-subset of 11 random points around the origin) with offsets from Q to Q + width, nearest
// first, and they include every facet within the width whose plane's nearest point lies on the
// facet (the search covers every direction up to that distance; a facet seen only past its
// boundary may be met as its neighbour instead).
TEST(FastQuality, NearFacetsAreTheHullsFacetsWithinTheWidth) {
  Rng rng(17);
  std::normal_distribution<double> normal(0.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Wrenches W(6, 11);
    for (int k = 0; k < W.cols(); ++k) {
      for (int r = 0; r < 6; ++r) W(r, k) = normal(rng);
    }
    const std::vector<BruteFacet> all = AllFacets(W);
    const QualityResult reference = QhullQuality(W);
    if (!reference.force_closure) continue;
    for (const double width : {0.0, 0.05, 0.3}) {
      internal::NearFacets near;
      near.width = width;
      near.max_count = 1000;
      std::array<int, 6> columns;
      const QualityResult r = internal::FastQualityWithFacet(W, {}, &columns, &near);
      ASSERT_NEAR(r.q, reference.q, 1e-12);
      ASSERT_FALSE(near.offsets.empty());
      EXPECT_NEAR(near.offsets.front(), r.q, 1e-12);
      for (std::size_t f = 1; f < near.offsets.size(); ++f) {
        EXPECT_GE(near.offsets[f],
                  near.offsets[f - 1] - 1e-9);  // in order, to the search's tolerance
      }
      const auto match = [&](const Wrench& u) {
        for (const BruteFacet& f : all) {
          if (f.normal.dot(u) > 1.0 - 1e-7) return &f;
        }
        return static_cast<const BruteFacet*>(nullptr);
      };
      for (std::size_t f = 0; f < near.normals.size(); ++f) {
        const BruteFacet* hull = match(near.normals[f]);
        ASSERT_NE(hull, nullptr) << "trial " << trial << ": a facet the brute force does not know";
        EXPECT_NEAR(hull->offset, near.offsets[f], 1e-9);
        EXPECT_LE(near.offsets[f], r.q + width + 1e-12);
      }
      for (const BruteFacet& f : all) {
        if (f.offset > r.q + width || f.distance > f.offset + 1e-9) continue;
        bool found = false;
        for (const Wrench& u : near.normals) found = found || f.normal.dot(u) > 1.0 - 1e-7;
        EXPECT_TRUE(found) << "trial " << trial << " width " << width << ": facet at " << f.offset
                           << " (Q " << r.q << ") not found";
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 15);
}

}  // namespace
}  // namespace trigrasp
