// Soft-finger contacts (GraspModel::contact = kSoft) and the smallest-friction score
// (MinimumFriction): the torsional columns by hand, force closure of an antipodal pair, the
// bipyramid law of the torsion's effect, agreement with the qhull reference, and the bisection
// against a brute-force scan of mu.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "trigrasp/error.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/quality/quality.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

GraspModel Soft(double torsion, double mu = 0.5, int m = 8) {
  GraspModel model;
  model.mu = mu;
  model.cone_edges = m;
  model.contact = ContactType::kSoft;
  model.torsion = torsion;
  return model;
}

// Two contacts at the centres of opposite faces of the cube [-1, 1]^3, pushing inward.
std::vector<Contact> AntipodalPair() {
  return {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 0)},
          {Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(-1, 0, 0)}};
}

double Q(const std::vector<Contact>& contacts, const GraspModel& model,
         Evaluator evaluator = Evaluator::kFast, Metric metric = Metric::kL1) {
  return GraspQuality(contacts, model, metric, evaluator).q;
}

TEST(SoftContact, AddsTwoTorsionalWrenchesComputedByHand) {
  Contact c{Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, 1)};
  GraspModel hard;
  hard.cone_edges = 4;
  hard.torque_scale = 2.0;
  GraspModel soft = hard;
  soft.contact = ContactType::kSoft;
  soft.torsion = 0.3;
  EXPECT_EQ(hard.wrenches_per_contact(), 4);
  EXPECT_EQ(soft.wrenches_per_contact(), 6);
  const Wrenches h = ContactWrenches({c}, hard);
  const Wrenches s = ContactWrenches({c}, soft);
  ASSERT_EQ(s.cols(), 6);
  EXPECT_EQ(s.leftCols(4), h);  // the cone's edges are the hard contact's
  Wrench t;
  t << 0, 0, 0, 0, 0, 0.15;  // [0; gamma n / rho] = [0; 0.3 (0, 0, 1) / 2]
  EXPECT_EQ(Wrench(s.col(4)), t);
  EXPECT_EQ(Wrench(s.col(5)), Wrench(-t));
  // Per-contact groups of 6 for the L-infinity metric.
  EXPECT_EQ(GraspQualityOptions(soft, Metric::kLinf, Evaluator::kFast).group_size, 6);
}

TEST(SoftContact, AnAntipodalPairClosesOnlyWhenSoft) {
  GraspModel hard;
  hard.mu = 0.5;
  for (const Evaluator e : {Evaluator::kFast, Evaluator::kQhull}) {
    // Nothing resists a torque about the line through two point contacts: a 5-D hull.
    EXPECT_LE(Q(AntipodalPair(), hard, e), 0.0);
    EXPECT_GT(Q(AntipodalPair(), Soft(0.1), e), 0.0);
    EXPECT_GT(Q(AntipodalPair(), Soft(0.1), e, Metric::kLinf), 0.0);
  }
}

// The hard pair's wrenches span the 5-D subspace without the torque about x, with the origin
// inside, at distance r from their hull's nearest facet there. The torsional wrenches +-g e_tx
// (g = torsion / rho) stand on that subspace's normal, so the soft hull is a bipyramid over the
// hard one, and the distance from the origin to the facet over a base facet at distance r is
// r g / sqrt(r^2 + g^2): 1 / Q^2 = 1 / r^2 + 1 / g^2. r from one torsion predicts the others.
TEST(SoftContact, TheTorsionRaisesQAsTheBipyramidOverTheHardHull) {
  for (const Evaluator e : {Evaluator::kFast, Evaluator::kQhull}) {
    const double g1 = 0.05;
    const double q1 = Q(AntipodalPair(), Soft(g1), e);
    const double inv_r2 = 1.0 / (q1 * q1) - 1.0 / (g1 * g1);
    ASSERT_GT(inv_r2, 0.0);
    for (const double g : {0.01, 0.2, 1.0, 5.0}) {
      const double predicted = 1.0 / std::sqrt(inv_r2 + 1.0 / (g * g));
      EXPECT_NEAR(Q(AntipodalPair(), Soft(g), e), predicted, 1e-12 * (1.0 + predicted)) << g;
    }
  }
}

// Random grasps of 2 to 4 contacts on the unit sphere, soft, both metrics: the exact fast
// evaluator and the qhull reference agree to 1e-9.
TEST(SoftContact, TheFastEvaluatorAgreesWithQhull) {
  Rng rng = StreamRng(17, 0);
  int closed = 0;
  for (int g = 0; g < 300; ++g) {
    const int n = 2 + g % 3;
    std::vector<Contact> contacts;
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d v;
      for (int k = 0; k < 3; ++k) v(k) = StandardNormal(rng);
      contacts.push_back({v.normalized(), v.normalized()});
    }
    const GraspModel model = Soft(0.02 + 0.3 * Uniform01(rng), 0.2 + 0.8 * Uniform01(rng), 4);
    const double fast = Q(contacts, model);
    EXPECT_NEAR(fast, Q(contacts, model, Evaluator::kQhull), 1e-9) << g;
    closed += fast > 0.0;
    if (g % 3 == 0) {
      EXPECT_NEAR(Q(contacts, model, Evaluator::kFast, Metric::kLinf),
                  Q(contacts, model, Evaluator::kQhull, Metric::kLinf), 1e-9)
          << g;
    }
  }
  EXPECT_GT(closed, 30);  // both sides of force closure are exercised
  EXPECT_LT(closed, 270);
}

TEST(SoftContact, TheModelIsChecked) {
  std::string why;
  GraspModel hard;
  hard.torsion = 0.1;
  EXPECT_FALSE(hard.IsValid(&why));
  EXPECT_EQ(why,
            "torsion applies to soft contacts only, got 0.10000000000000001 for a hard contact");
  EXPECT_FALSE(Soft(0.0).IsValid(&why));
  EXPECT_EQ(why, "torsion must be > 0 and at most 1000000 times the torque scale 1, got 0");
  EXPECT_FALSE(Soft(2e6).IsValid(&why));
  EXPECT_FALSE(Soft(std::nan("")).IsValid(&why));
  EXPECT_TRUE(Soft(1e6).IsValid(&why));
  EXPECT_THROW(ContactWrenches(AntipodalPair(), Soft(-1.0)), InputError);
  EXPECT_EQ(ParseContactType("soft"), ContactType::kSoft);
  try {
    ParseContactType("firm");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown contact type 'firm' (expected hard or soft)");
  }
}

// The bisection against a scan of mu in steps of 1e-3 (an independent search of the same
// threshold) on random 3-contact sphere grasps, hard and soft.
TEST(MinimumFriction, FindsTheThresholdAScanFinds) {
  Rng rng = StreamRng(5, 0);
  int finite = 0;
  for (int g = 0; g < 40; ++g) {
    std::vector<Contact> contacts;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d v;
      for (int k = 0; k < 3; ++k) v(k) = StandardNormal(rng);
      contacts.push_back({v.normalized(), v.normalized()});
    }
    GraspModel model = g % 2 ? Soft(0.1, 0.5, 6) : GraspModel();
    model.cone_edges = 6;
    const double mu = MinimumFriction(contacts, model, Metric::kL1, Evaluator::kFast, 2.0);
    double scanned = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 2000; ++k) {
      model.mu = 1e-3 * k;
      if (Q(contacts, model) > 0.0) {
        scanned = model.mu;
        break;
      }
    }
    if (std::isinf(scanned)) {
      EXPECT_TRUE(std::isinf(mu)) << g;
      continue;
    }
    ++finite;
    EXPECT_LE(mu, scanned + 1e-4) << g;
    EXPECT_GT(mu, scanned - 1e-3 - 1e-4) << g;
    model.mu = mu;
    EXPECT_GT(Q(contacts, model), 0.0) << g;  // the upper end of the bracket closes
  }
  EXPECT_GT(finite, 5);
}

TEST(MinimumFriction, EndsOfTheRange) {
  GraspModel hard;
  // Two hard contacts never close: no mu does it.
  EXPECT_TRUE(std::isinf(MinimumFriction(AntipodalPair(), hard, Metric::kL1, Evaluator::kFast)));
  // A soft antipodal pair closes with any friction at all.
  EXPECT_LE(MinimumFriction(AntipodalPair(), Soft(0.1), Metric::kL1, Evaluator::kFast), 1e-4);
  EXPECT_THROW(MinimumFriction(AntipodalPair(), hard, Metric::kL1, Evaluator::kFast, 0.0),
               InputError);
  EXPECT_THROW(MinimumFriction(AntipodalPair(), hard, Metric::kL1, Evaluator::kFast, 1.0, 0.0),
               InputError);
}

}  // namespace
}  // namespace trigrasp
