// Longer than one room on purpose: the brute-force oracles (BruteForceQ over every 6-subset,
// BruteForceDistance over every affinely independent subset) live next to the tests they judge.
#include "trigrasp/quality/qhull_quality.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "trigrasp/error.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/min_norm_point.h"
#include "trigrasp/quality/quality.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using ::testing::ThrowsMessage;
using Vector6d = Eigen::Matrix<double, 6, 1>;

QualityOptions Reference(Metric metric = Metric::kL1) {
  QualityOptions options;
  options.evaluator = Evaluator::kQhull;
  options.metric = metric;
  return options;
}

double Q(const Wrenches& W) { return EvaluateQuality(W, Reference()).q; }

// dist(0, conv W) by brute force over affinely independent subsets of at most 7 columns (the
// projection of the origin onto each affine hull, kept when its weights are non-negative).
double BruteForceDistance(const Wrenches& P) {
  const int n = static_cast<int>(P.cols());
  double best = std::numeric_limits<double>::infinity();
  for (unsigned mask = 1; mask < (1u << n); ++mask) {
    std::vector<int> idx;
    for (int i = 0; i < n; ++i) {
      if (mask & (1u << i)) idx.push_back(i);
    }
    const int k = static_cast<int>(idx.size());
    if (k > 7) continue;
    Vector6d y = P.col(idx[0]);
    Eigen::VectorXd mu = Eigen::VectorXd::Ones(1);
    if (k > 1) {
      Eigen::MatrixXd D(6, k - 1);
      for (int c = 1; c < k; ++c) D.col(c - 1) = P.col(idx[c]) - P.col(idx[0]);
      Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(D);
      qr.setThreshold(1e-9);
      if (qr.rank() < k - 1) continue;
      const Eigen::VectorXd a = qr.solve(-P.col(idx[0]));
      y += D * a;
      mu.resize(k);
      mu(0) = 1.0 - a.sum();
      mu.tail(k - 1) = a;
    }
    if (mu.minCoeff() < -1e-12) continue;
    best = std::min(best, y.norm());
  }
  return best;
}

// Q by brute force for a small full-dimensional set: every 6-subset spanning a hyperplane that
// has all points on one side supports a facet (or a face) of the hull; the origin is interior
// when every such hyperplane leaves it on the inner side, and then Q is the smallest distance.
// Otherwise Q = -dist(0, hull).
double BruteForceQ(const Wrenches& P) {
  const int n = static_cast<int>(P.cols());
  const double scale = P.colwise().norm().maxCoeff();
  const double tol = 1e-10 * scale;
  const Wrenches centred = P.colwise() - P.rowwise().mean();
  if (Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues()(5) < 1e-9 * scale) {
    const double d = BruteForceDistance(P);  // lower-dimensional: no interior
    return d <= tol ? 0.0 : -d;
  }
  double min_offset = std::numeric_limits<double>::infinity();
  std::vector<int> idx(6);
  std::vector<bool> pick(n, false);
  std::fill(pick.begin(), pick.begin() + 6, true);
  do {
    for (int i = 0, c = 0; i < n; ++i) {
      if (pick[i]) idx[c++] = i;
    }
    Eigen::Matrix<double, 6, 5> D;
    for (int c = 1; c < 6; ++c) D.col(c - 1) = P.col(idx[c]) - P.col(idx[0]);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(D.transpose(), Eigen::ComputeFullV);
    if (svd.singularValues()(4) < 1e-9 * scale) continue;
    Vector6d u = svd.matrixV().col(5);
    double b = u.dot(P.col(idx[0]));
    const Eigen::VectorXd h = P.transpose() * u;
    if (h.maxCoeff() <= b + tol) {
    } else if (h.minCoeff() >= b - tol) {
      u = -u;
      b = -b;
    } else {
      continue;  // points on both sides: not supporting
    }
    min_offset = std::min(min_offset, b);
  } while (std::prev_permutation(pick.begin(), pick.end()));
  if (min_offset > tol) return min_offset;
  const double d = BruteForceDistance(P);
  return d <= tol ? 0.0 : -d;
}

Eigen::MatrixXd RandomOrthogonal(Rng& rng, int n) {
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) A(i, j) = StandardNormal(rng);
  }
  return Eigen::HouseholderQR<Eigen::MatrixXd>(A).householderQ();
}

Eigen::Matrix3d RandomRotation(Rng& rng) {
  Eigen::Matrix3d R = RandomOrthogonal(rng, 3);
  if (R.determinant() < 0) R.col(0) = -R.col(0);
  return R;
}

Wrenches RandomPoints(Rng& rng, int n, int dim, double shift) {
  const Eigen::MatrixXd Qm = RandomOrthogonal(rng, 6);
  Vector6d offset;
  for (int k = 0; k < 6; ++k) offset(k) = StandardNormal(rng);
  offset *= shift / offset.norm();
  Wrenches P(6, n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd c(dim);
    for (int k = 0; k < dim; ++k) c(k) = StandardNormal(rng);
    P.col(i) = Qm.leftCols(dim) * c + offset;
  }
  return P;
}

// n points around the origin: random ones and noisy negatives of them, so that the origin is
// usually interior.
Wrenches SymmetricPoints(Rng& rng, int n, double noise) {
  Wrenches P = RandomPoints(rng, n, 6, 0.0);
  for (int i = n / 2; i < n; ++i) {
    P.col(i) = -P.col(i - n / 2) + noise * RandomPoints(rng, 1, 6, 0.0).col(0);
  }
  return P;
}

Eigen::Vector3d RandomUnit(Rng& rng) {
  Eigen::Vector3d v(StandardNormal(rng), StandardNormal(rng), StandardNormal(rng));
  return v.normalized();
}

std::vector<Contact> SphereContacts(Rng& rng, int n) {
  std::vector<Contact> contacts(n);
  for (Contact& c : contacts) {
    c.p = RandomUnit(rng);
    c.n_out = c.p;
  }
  return contacts;
}

TEST(QhullQuality, CrossPolytopeHasInradiusOneOverSqrtSix) {
  // conv(+-e_i) = {|x|_1 <= 1}: its facets x . s = 1 (s in {+-1}^6) lie at 1/|s| = 1/sqrt(6).
  Wrenches W(6, 12);
  W << Eigen::Matrix<double, 6, 6>::Identity(), -Eigen::Matrix<double, 6, 6>::Identity();
  const QualityResult r = EvaluateQuality(W, Reference());
  EXPECT_NEAR(r.q, 1.0 / std::sqrt(6.0), 1e-14);
  EXPECT_TRUE(r.force_closure);
  EXPECT_EQ(r.evaluator, Evaluator::kQhull);
  EXPECT_EQ(r.facets, 64);
  ASSERT_TRUE(r.has_facet);
  EXPECT_NEAR(r.facet_offset, r.q, 1e-15);
  EXPECT_NEAR(r.facet_normal.cwiseAbs().maxCoeff(), 1.0 / std::sqrt(6.0), 1e-14);
  EXPECT_NEAR(r.facet_normal.cwiseAbs().minCoeff(), 1.0 / std::sqrt(6.0), 1e-14);
  EXPECT_TRUE(r.degeneracy.empty());
}

TEST(QhullQuality, RegularSimplexAroundTheOrigin) {
  // 7 unit vectors with pairwise dot -1/6 (centred standard simplex of R^7, in a basis of the
  // hyperplane sum = 0): the inradius of a regular 6-simplex with circumradius 1 is 1/6.
  Eigen::Matrix<double, 7, 7> C = Eigen::Matrix<double, 7, 7>::Identity();
  C.rowwise() -= Eigen::Matrix<double, 1, 7>::Constant(1.0 / 7.0);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(C, Eigen::ComputeFullU);
  const Eigen::MatrixXd B = svd.matrixU().leftCols(6);  // orthonormal basis of sum = 0
  Wrenches W = B.transpose() * C;
  W = W.array().rowwise() / W.colwise().norm().array();
  EXPECT_NEAR(W.col(0).dot(W.col(1)), -1.0 / 6.0, 1e-14);
  EXPECT_NEAR(Q(W), 1.0 / 6.0, 1e-13);
  for (double r : {0.01, 3.0, 250.0}) EXPECT_NEAR(Q(r * W), r / 6.0, 1e-13 * r);
}

TEST(QhullQuality, ShiftedPointsGiveMinusTheirDistance) {
  Wrenches W(6, 12);
  W << Eigen::Matrix<double, 6, 6>::Identity(), -Eigen::Matrix<double, 6, 6>::Identity();
  // Moving the cross-polytope by t e_1 (t > 1) puts its vertex -e_1 + t e_1 nearest: t - 1.
  for (double t : {1.5, 2.0, 7.0}) {
    const Wrenches S = W.colwise() + t * Vector6d::Unit(0);
    const QualityResult r = EvaluateQuality(S, Reference());
    EXPECT_NEAR(r.q, -(t - 1.0), 1e-13);
    EXPECT_FALSE(r.force_closure);
    ASSERT_TRUE(r.has_facet);
    EXPECT_LT((r.facet_normal + Vector6d::Unit(0)).norm(), 1e-13);  // u = -x*/|x*|
    EXPECT_NEAR(r.facet_offset, r.q, 1e-15);
    EXPECT_LE((S.transpose() * r.facet_normal).maxCoeff(), r.facet_offset + 1e-13);
  }
  // Inside but off centre: t = 0.25 along e_1 + e_2 direction moves the nearest facet closer.
  const Vector6d s = 0.25 * Vector6d::Ones() / std::sqrt(6.0);
  EXPECT_NEAR(Q(W.colwise() + s), 1.0 / std::sqrt(6.0) - 0.25, 1e-13);
  // On the boundary: the facet through the origin.
  EXPECT_EQ(Q(W.colwise() + Vector6d::Ones() / 6.0), 0.0);
}

TEST(QhullQuality, TwoContactsAreNeverInForceClosure) {
  Rng rng(42);
  GraspModel model;
  for (int trial = 0; trial < 40; ++trial) {
    model.mu = 0.2 + Uniform01(rng);
    const std::vector<Contact> contacts = SphereContacts(rng, 2);
    const QualityResult r = EvaluateQuality(ContactWrenches(contacts, model), Reference());
    EXPECT_LE(r.q, 0.0);
    EXPECT_FALSE(r.force_closure);
  }
  // Antipodal contacts on a sphere: the torques about the normal line are missing, so the hull
  // is full-dimensional only through the friction torques; Q = 0 exactly or below.
  std::vector<Contact> antipodal(2);
  antipodal[0].p = antipodal[0].n_out = Eigen::Vector3d::UnitX();
  antipodal[1].p = antipodal[1].n_out = -Eigen::Vector3d::UnitX();
  const QualityResult r = EvaluateQuality(ContactWrenches(antipodal, model), Reference());
  EXPECT_EQ(r.q, 0.0);
  EXPECT_THAT(r.degeneracy, StartsWith("lower-dimensional hull (rank 5)"));
  EXPECT_FALSE(r.has_facet);
}

TEST(QhullQuality, InvariantUnderRotationScaleAndPermutation) {
  Rng rng(2718);
  GraspModel model;
  model.mu = 0.6;
  int closures = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const std::vector<Contact> contacts = SphereContacts(rng, 4);
    const Wrenches W = ContactWrenches(contacts, model);
    const double q = Q(W);
    closures += q > 0;

    // block-diag(R, R) on forces and torques.
    const Eigen::Matrix3d R = RandomRotation(rng);
    Eigen::Matrix<double, 6, 6> RR = Eigen::Matrix<double, 6, 6>::Zero();
    RR.topLeftCorner<3, 3>() = R;
    RR.bottomRightCorner<3, 3>() = R;
    EXPECT_NEAR(Q(RR * W), q, 1e-9);

    // The object, its contacts and its centre scaled by k (rho scales with them).
    const double k = std::exp(4.0 * Uniform01(rng) - 2.0);
    std::vector<Contact> scaled = contacts;
    for (Contact& c : scaled) c.p = k * c.p + Eigen::Vector3d(1, 2, 3) * k;
    GraspModel scaled_model = model;
    scaled_model.torque_origin = Eigen::Vector3d(1, 2, 3) * k;
    scaled_model.torque_scale = k * model.torque_scale;
    EXPECT_NEAR(Q(ContactWrenches(scaled, scaled_model)), q, 1e-9);

    // Any order of the columns.
    std::vector<int> order(W.cols());
    std::iota(order.begin(), order.end(), 0);
    for (int i = static_cast<int>(order.size()) - 1; i > 0; --i) {
      std::swap(order[i], order[UniformInt(rng, i + 1)]);
    }
    Wrenches P(6, W.cols());
    for (int i = 0; i < W.cols(); ++i) P.col(i) = W.col(order[i]);
    EXPECT_NEAR(Q(P), q, 1e-9);
  }
  EXPECT_GT(closures, 2);
  EXPECT_LT(closures, 12);
}

TEST(QhullQuality, AgreesWithBruteForceOnRandomSets) {
  Rng rng(31337);
  int inside = 0, outside = 0, boundary = 0, lower = 0;
  for (int trial = 0; trial < 2400; ++trial) {
    const int kind = trial % 4;
    const int n = 7 + UniformInt(rng, 3);  // 7..9 points
    Wrenches W;
    if (kind == 3) {
      W = RandomPoints(rng, n, 3 + UniformInt(rng, 3), 0.0);  // rank 3..5 through the origin...
      if (trial % 8 == 3) W.colwise() += RandomPoints(rng, 1, 6, 0.5).col(0);  // ...or not
    } else {
      W = kind == 1 ? RandomPoints(rng, n, 6, 1.0 + Uniform01(rng)) : SymmetricPoints(rng, n, 0.5);
    }
    double expected = BruteForceQ(W);
    if (kind == 2 && expected > 0) {
      // Move the nearest facet onto the origin.
      const QualityResult r = EvaluateQuality(W, Reference());
      ASSERT_TRUE(r.has_facet);
      W.colwise() -= r.q * r.facet_normal;
      expected = 0.0;
    }
    const QualityResult r = EvaluateQuality(W, Reference());
    const double scale = W.colwise().norm().maxCoeff();
    ASSERT_NEAR(r.q, expected, 1e-9 * scale) << "trial " << trial << " kind " << kind;
    EXPECT_EQ(r.force_closure, r.q > 0.0);
    if (r.has_facet) {
      EXPECT_NEAR(r.facet_normal.norm(), 1.0, 1e-12);
      EXPECT_LE((W.transpose() * r.facet_normal).maxCoeff(), r.facet_offset + 1e-12 * scale);
      if (r.q != 0.0) {
        EXPECT_NEAR(r.facet_offset, r.q, 1e-11 * scale);
      }
    }
    inside += expected > 0;
    outside += expected < 0;
    boundary += kind == 2 && expected == 0.0;
    lower += r.degeneracy.rfind("lower-dimensional", 0) == 0;
  }
  EXPECT_GT(inside, 150);
  EXPECT_GT(outside, 600);
  EXPECT_GT(boundary, 100);
  EXPECT_GT(lower, 500);
}

TEST(QhullQuality, AgreesWithMinNormPointOnGraspsOutsideForceClosure) {
  Rng rng(99);
  GraspModel model;
  model.mu = 0.3;
  model.cone_edges = 6;
  int checked = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const Wrenches W = ContactWrenches(SphereContacts(rng, 3), model);
    const QualityResult r = EvaluateQuality(W, Reference());
    const MinNormPointResult m = MinNormPoint(W);
    if (m.origin_inside) {
      EXPECT_GE(r.q, 0.0);
    } else {
      EXPECT_NEAR(r.q, -m.distance, 1e-12);
      ++checked;
    }
  }
  EXPECT_GT(checked, 5);
}

TEST(QhullQuality, LInfinityIsTheL1QualityOfTheMinkowskiSum) {
  Rng rng(5);
  GraspModel model;
  model.cone_edges = 4;
  for (int trial = 0; trial < 6; ++trial) {
    const Wrenches W = ContactWrenches(SphereContacts(rng, 3), model);
    Wrenches sum(6, 64);
    int c = 0;
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) {
        for (int d = 0; d < 4; ++d) sum.col(c++) = W.col(a) + W.col(4 + b) + W.col(8 + d);
      }
    }
    QualityOptions options = Reference(Metric::kLinf);
    options.group_size = 4;
    EXPECT_NEAR(EvaluateQuality(W, options).q, Q(sum), 1e-12);
  }
}

TEST(EvaluateQuality, RejectsBadInput) {
  EXPECT_THAT([] { EvaluateQuality(Wrenches(6, 0), Reference()); },
              ThrowsMessage<InputError>("no wrenches (N = 0)"));
  Wrenches W = Wrenches::Ones(6, 16);
  W(4, 3) = std::nan("");
  EXPECT_THAT([&] { EvaluateQuality(W, Reference()); },
              ThrowsMessage<InputError>("wrench 3 entry 4 is not finite"));
  QualityOptions linf = Reference(Metric::kLinf);
  linf.group_size = 3;
  EXPECT_THAT([&] { EvaluateQuality(Wrenches::Ones(6, 16), linf); },
              ThrowsMessage<InputError>(
                  "the L-infinity metric needs whole contacts: 16 wrenches are not a multiple of "
                  "group_size 3"));
  linf.group_size = 0;
  EXPECT_THAT([&] { EvaluateQuality(Wrenches::Ones(6, 16), linf); },
              ThrowsMessage<InputError>("group_size must be at least 1, got 0"));
  linf.group_size = 8;
  EXPECT_THAT([&] { EvaluateQuality(Wrenches::Ones(6, 32), linf); },
              ThrowsMessage<InputError>("the L-infinity metric would enumerate 8^4 Minkowski "
                                        "points, more than max_linf_points = 1296"));
  EXPECT_THAT([] { ParseMetric("l2"); },
              ThrowsMessage<InputError>(HasSubstr("unknown metric 'l2' (expected l1 or linf)")));
  EXPECT_THAT(
      [] { ParseEvaluator("gjk"); },
      ThrowsMessage<InputError>(HasSubstr("unknown evaluator 'gjk' (expected fast or qhull)")));
  EXPECT_EQ(ParseMetric(MetricName(Metric::kLinf)), Metric::kLinf);
  EXPECT_EQ(ParseEvaluator(EvaluatorName(Evaluator::kQhull)), Evaluator::kQhull);
}

TEST(QhullQuality, RejectsBadInputInTheWordsOfEvaluateQuality) {
  EXPECT_THAT([] { QhullQuality(Wrenches(6, 0)); },
              ThrowsMessage<InputError>("no wrenches (N = 0)"));
  Wrenches W = Wrenches::Ones(6, 16);
  W(2, 7) = -std::numeric_limits<double>::infinity();
  EXPECT_THAT([&] { QhullQuality(W); },
              ThrowsMessage<InputError>("wrench 7 entry 2 is not finite"));
  // The columns are read as L1 points whatever the metric: no group layout to check.
  QualityOptions linf = Reference(Metric::kLinf);
  linf.group_size = 0;
  Rng rng(3);
  EXPECT_TRUE(std::isfinite(QhullQuality(SymmetricPoints(rng, 16, 0.1), linf).q));
}

TEST(QhullQuality, NeverThrowsOnDegenerateGrasps) {
  // Nearly coincident contacts and tiny friction make almost flat, nearly coplanar hulls.
  Rng rng(8);
  GraspModel model;
  for (int trial = 0; trial < 20; ++trial) {
    model.mu = trial % 2 ? 1e-6 : 0.5;
    std::vector<Contact> contacts = SphereContacts(rng, 4);
    contacts[1].p = (contacts[0].p + 1e-9 * RandomUnit(rng)).normalized();
    contacts[1].n_out = contacts[1].p;
    const QualityResult r = EvaluateQuality(ContactWrenches(contacts, model), Reference());
    EXPECT_TRUE(std::isfinite(r.q));
  }
}

}  // namespace
}  // namespace trigrasp
