#include "trigrasp/quality/min_norm_point.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "trigrasp/error.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/internal/support.h"
#include "trigrasp/quality/internal/support_min_norm_point.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using Points = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// dist(0, conv P) by brute force: the nearest point lies in the relative interior of the hull of
// some affinely independent subset of at most 7 columns, where it is the projection of the
// origin onto that subset's affine hull. Every projection with non-negative barycentric weights
// is a point of conv P, so the smallest such norm is the distance.
double BruteForceDistance(const Points& P) {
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
      if (qr.rank() < k - 1) continue;  // affinely dependent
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

Points RandomPoints(Rng& rng, int n, int dim, double shift) {
  Eigen::MatrixXd basis = Eigen::MatrixXd::Zero(6, 6);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) basis(i, j) = StandardNormal(rng);
  }
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(basis).householderQ();
  Vector6d offset;
  for (int k = 0; k < 6; ++k) offset(k) = StandardNormal(rng);
  offset *= shift / offset.norm();
  Points P(6, n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd c(dim);
    for (int k = 0; k < dim; ++k) c(k) = StandardNormal(rng);
    P.col(i) = Q.leftCols(dim) * c + offset;
  }
  return P;
}

// n points around the origin: random ones and noisy negatives of them, so that the origin is
// usually interior.
Points SymmetricPoints(Rng& rng, int n, double noise) {
  Points P = RandomPoints(rng, n, 6, 0.0);
  for (int i = n / 2; i < n; ++i) {
    P.col(i) = -P.col(i - n / 2) + noise * RandomPoints(rng, 1, 6, 0.0).col(0);
  }
  return P;
}

void ExpectValidResult(const Points& P, const MinNormPointResult& r) {
  ASSERT_EQ(r.active.size(), r.weights.size());
  ASSERT_FALSE(r.active.empty());
  ASSERT_LE(r.active.size(), 7u);
  double sum = 0.0;
  Vector6d x = Vector6d::Zero();
  for (size_t i = 0; i < r.active.size(); ++i) {
    EXPECT_GT(r.weights[i], 0.0);
    sum += r.weights[i];
    x += r.weights[i] * P.col(r.active[i]);
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_LT((x - r.point).norm(), 1e-10);
  EXPECT_NEAR(r.distance, r.point.norm(), 1e-15);
  EXPECT_LE(r.lower_bound, r.distance + 1e-15);
  EXPECT_TRUE(r.converged);
}

TEST(MinNormPoint, SinglePointAndSegment) {
  Points P(6, 1);
  P.col(0) << 3, 4, 0, 0, 0, 0;
  auto r = MinNormPoint(P);
  EXPECT_DOUBLE_EQ(r.distance, 5.0);
  EXPECT_FALSE(r.origin_inside);

  // Segment from (1, -1) to (1, 1) in the first two coordinates: nearest point (1, 0).
  P.resize(6, 2);
  P.col(0) << 1, -1, 0, 0, 0, 0;
  P.col(1) << 1, 1, 0, 0, 0, 0;
  r = MinNormPoint(P);
  EXPECT_NEAR(r.distance, 1.0, 1e-15);
  EXPECT_NEAR(r.point(1), 0.0, 1e-15);
  ASSERT_EQ(r.active.size(), 2u);
  EXPECT_NEAR(r.weights[0], 0.5, 1e-15);
  ExpectValidResult(P, r);
}

TEST(MinNormPoint, CrossPolytopeContainsTheOrigin) {
  Points P(6, 12);
  P << Eigen::Matrix<double, 6, 6>::Identity(), -Eigen::Matrix<double, 6, 6>::Identity();
  const auto r = MinNormPoint(P);
  EXPECT_TRUE(r.origin_inside);
  EXPECT_LT(r.distance, 1e-15);
}

TEST(MinNormPoint, ShiftedSimplexFaceDistance) {
  // The standard simplex conv(e_1..e_6) is at distance 1/sqrt(6) (its centroid); moved by t
  // along (1,..,1)/sqrt(6), at 1/sqrt(6) + t.
  Points P = Eigen::Matrix<double, 6, 6>::Identity();
  const Vector6d u = Vector6d::Ones() / std::sqrt(6.0);
  for (double t : {0.0, 0.5, 10.0}) {
    const Points Q = P.colwise() + t * u;
    const auto r = MinNormPoint(Q);
    EXPECT_NEAR(r.distance, 1.0 / std::sqrt(6.0) + t, 1e-14);
    EXPECT_LT((r.point - (1.0 / std::sqrt(6.0) + t) * u).norm(), 1e-14);
    ExpectValidResult(Q, r);
  }
}

TEST(MinNormPoint, AgreesWithBruteForceOnRandomSets) {
  Rng rng(20240601);
  int inside = 0, outside = 0, lower = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + UniformInt(rng, 9);
    const int dim = 1 + UniformInt(rng, 6);
    const double shift = 3.0 * Uniform01(rng);
    const Points P = trial % 3 == 0 ? SymmetricPoints(rng, 7 + UniformInt(rng, 3), 0.5)
                                    : RandomPoints(rng, n, dim, shift);
    const auto r = MinNormPoint(P);
    ExpectValidResult(P, r);
    const double brute = BruteForceDistance(P);
    const double scale = P.colwise().norm().maxCoeff();
    ASSERT_NEAR(r.distance, brute, 1e-10 * scale) << "trial " << trial;
    EXPECT_EQ(r.origin_inside, brute <= 1e-12 * scale) << "trial " << trial;
    inside += r.origin_inside;
    outside += !r.origin_inside;
    lower += dim < 6 || n < 7;
  }
  // The generator covers all three kinds of set.
  EXPECT_GT(inside, 150);
  EXPECT_GT(outside, 1000);
  EXPECT_GT(lower, 1000);
}

TEST(MinNormPoint, DegenerateConeEdgeSetsAgreeWithBruteForce) {
  // Points on a few 2-flats, as friction-cone wrenches are: 3 "contacts" of 3 coplanar points.
  Rng rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    Points P(6, 9);
    for (int c = 0; c < 3; ++c) {
      const Points base = RandomPoints(rng, 3, 6, 0.5 * Uniform01(rng));
      for (int j = 0; j < 3; ++j) P.col(3 * c + j) = base.col(j);
    }
    const auto r = MinNormPoint(P);
    ExpectValidResult(P, r);
    ASSERT_NEAR(r.distance, BruteForceDistance(P), 1e-10) << "trial " << trial;
  }
}

TEST(MinNormPoint, ScalesWithThePoints) {
  Rng rng(9);
  const Points P = RandomPoints(rng, 9, 6, 2.0);
  const double d = MinNormPoint(P).distance;
  for (double k : {1e-6, 1e-3, 1e3, 1e6}) {
    EXPECT_NEAR(MinNormPoint(k * P).distance, k * d, 1e-11 * k * d);
  }
}

// MinNormPoint is the independent oracle of the fast evaluator's first stage, Wolfe's algorithm
// on support queries (internal/support_min_norm_point.h): on the same hull, given as explicit
// points here and as a support function there, both find the same nearest distance, and when
// the origin is inside, the support-query version hands on a simplex of hull points around it.
template <class Support>
void ExpectSameNearestPoint(const Support& support, const Points& hull_points, double scale,
                            int* outside, int* inside, const std::string& what) {
  const MinNormPointResult oracle = MinNormPoint(hull_points);
  using End = internal::SupportMinNormResult::End;
  const internal::SupportMinNormResult r = internal::SupportMinNormPoint(
      support, Vector6d::UnitX(), scale, -std::numeric_limits<double>::infinity());
  ASSERT_NE(r.end, End::kFailed) << what << ": " << r.failure;
  ASSERT_NE(r.end, End::kBelowCutoff) << what;
  if (r.end == End::kOutside) {
    EXPECT_FALSE(oracle.origin_inside) << what;
    EXPECT_NEAR(-r.value, oracle.distance, 1e-10 * scale) << what;
    EXPECT_LT((r.direction + oracle.point / oracle.distance).norm(), 1e-6) << what;
    ++*outside;
    return;
  }
  EXPECT_LE(oracle.distance, 1e-10 * scale) << what;
  ++*inside;
  if (r.end != End::kFullSimplex) return;  // lower-dimensional: no simplex
  ASSERT_EQ(r.simplex.cols(), 7) << what;
  const Points simplex = r.simplex;
  EXPECT_LE(MinNormPoint(simplex).distance, 1e-10 * scale) << what;
  const Eigen::Matrix<double, 6, 6> edges = simplex.rightCols<6>().colwise() - simplex.col(0);
  EXPECT_GT(std::abs(edges.determinant()), 0.0) << what;
}

TEST(MinNormPoint, IsTheOracleOfTheSupportQueryVersionOnPointSets) {
  Rng rng(11);
  int outside = 0, inside = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const Points P = trial % 2 == 0
                         ? RandomPoints(rng, 7 + UniformInt(rng, 25), 6, 0.4 * (trial % 7))
                         : SymmetricPoints(rng, 8 + UniformInt(rng, 20), 0.8);
    const Wrenches W = P;
    ExpectSameNearestPoint(internal::L1Support{W}, P, P.colwise().norm().maxCoeff(), &outside,
                           &inside, "trial " + std::to_string(trial));
  }
  EXPECT_GT(outside, 150);
  EXPECT_GT(inside, 150);
}

TEST(MinNormPoint, IsTheOracleOfTheSupportQueryVersionOnMinkowskiSums) {
  // L-infinity: the support query sums the contacts' supports; the oracle gets the 3^4 points.
  Rng rng(12);
  int outside = 0, inside = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Contact> contacts(4);
    for (Contact& c : contacts) {
      Eigen::Vector3d v;
      for (int k = 0; k < 3; ++k) v(k) = StandardNormal(rng);
      c.p = c.n_out = v.normalized();
    }
    GraspModel model;
    model.mu = 0.2 + 0.8 * Uniform01(rng);
    model.cone_edges = 3;
    const Wrenches W = ContactWrenches(contacts, model);
    double scale = 0.0;
    for (int c = 0; c < 4; ++c) scale += W.middleCols(3 * c, 3).colwise().norm().maxCoeff();
    Points sum(6, 81);
    for (int p = 0; p < 81; ++p) {
      sum.col(p) = W.col(p % 3) + W.col(3 + p / 3 % 3) + W.col(6 + p / 9 % 3) + W.col(9 + p / 27);
    }
    ExpectSameNearestPoint(internal::LinfSupport{W, 3}, sum, scale, &outside, &inside,
                           "trial " + std::to_string(trial));
  }
  EXPECT_GT(outside, 20);
  EXPECT_GT(inside, 20);
}

TEST(MinNormPoint, RejectsEmptyAndNonFiniteInput) {
  EXPECT_THAT([] { MinNormPoint(Points(6, 0)); },
              ThrowsMessage<InputError>(HasSubstr("empty point set")));
  Points P = Points::Ones(6, 3);
  P(2, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THAT([&] { MinNormPoint(P); },
              ThrowsMessage<InputError>(HasSubstr("column 1 is not finite")));
}

}  // namespace
}  // namespace trigrasp
