// SolveMaxMinStep, the polish's linear program (GLPK): against the value of a box-only program
// known in closed form and against an enumeration of every vertex of small random programs.
#include "trigrasp/planner/internal/max_min_step.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include "combinations.h"

namespace trigrasp::internal {
namespace {

// The optimum of max t, t - G.col(f) . a <= c(f), A a <= b, lower <= a <= upper, by brute force:
// every choice of m + 1 constraints (rows, boxes, each bound as an equation) that fixes (a, t),
// feasible to `tolerance`, the largest t.
double VertexEnumeration(const Eigen::MatrixXd& G, const Eigen::VectorXd& c,
                         const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                         const Eigen::MatrixXd& A, const Eigen::VectorXd& b, double tolerance) {
  const int m = static_cast<int>(G.rows()), k = static_cast<int>(G.cols());
  const int r = static_cast<int>(A.rows());
  // All constraints as rows of [coefficients of a, of t] <= right-hand side.
  std::vector<Eigen::VectorXd> rows;
  std::vector<double> rhs;
  for (int f = 0; f < k; ++f) {
    Eigen::VectorXd row(m + 1);
    row << -G.col(f), 1.0;
    rows.push_back(row);
    rhs.push_back(c(f));
  }
  for (int q = 0; q < r; ++q) {
    Eigen::VectorXd row(m + 1);
    row << A.row(q).transpose(), 0.0;
    rows.push_back(row);
    rhs.push_back(b(q));
  }
  for (int j = 0; j < m; ++j) {
    Eigen::VectorXd up = Eigen::VectorXd::Zero(m + 1), down = up;
    up(j) = 1.0;
    down(j) = -1.0;
    rows.push_back(up);
    rhs.push_back(upper(j));
    rows.push_back(down);
    rhs.push_back(-lower(j));
  }
  const int total = static_cast<int>(rows.size());
  double best = -std::numeric_limits<double>::infinity();
  testing_combinations::ForEachSubset(total, m + 1, [&](const std::vector<int>& pick) {
    Eigen::MatrixXd M(m + 1, m + 1);
    Eigen::VectorXd y(m + 1);
    for (int i = 0; i <= m; ++i) {
      M.row(i) = rows[pick[i]].transpose();
      y(i) = rhs[pick[i]];
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
    if (!lu.isInvertible()) return;
    const Eigen::VectorXd x = lu.solve(y);
    for (int i = 0; i < total; ++i) {
      if (rows[i].dot(x) > rhs[i] + tolerance) return;
    }
    best = std::max(best, x(m));
  });
  return best;
}

TEST(MaxMinStep, OneFunctionGoesToTheBoxCornerItPointsTo) {
  // max g . a over |a_j| <= 0.3: sum |g_j| 0.3, at a = 0.3 sign(g); a fixed coordinate stays 0.
  Eigen::MatrixXd G(4, 1);
  G << 1.5, -2.0, 0.25, 7.0;
  Eigen::VectorXd lower = Eigen::VectorXd::Constant(4, -0.3), upper = -lower;
  lower(3) = upper(3) = 0.0;
  const MaxMinStep s = SolveMaxMinStep(G, Eigen::VectorXd::Zero(1), lower, upper,
                                       Eigen::MatrixXd(0, 4), Eigen::VectorXd(0));
  ASSERT_TRUE(s.solved) << s.message;
  EXPECT_NEAR(s.value, 0.3 * (1.5 + 2.0 + 0.25), 1e-12);
  EXPECT_NEAR(s.a(0), 0.3, 1e-12);
  EXPECT_NEAR(s.a(1), -0.3, 1e-12);
  EXPECT_NEAR(s.a(2), 0.3, 1e-12);
  EXPECT_EQ(s.a(3), 0.0);
}

TEST(MaxMinStep, TwoOpposedFunctionsTieAtTheirCrossing) {
  // min(a, 1 - a) on [-5, 5]: 1/2 at a = 1/2, in the box's interior.
  Eigen::MatrixXd G(1, 2);
  G << 1.0, -1.0;
  Eigen::VectorXd c(2);
  c << 0.0, 1.0;
  const MaxMinStep s =
      SolveMaxMinStep(G, c, Eigen::VectorXd::Constant(1, -5.0), Eigen::VectorXd::Constant(1, 5.0),
                      Eigen::MatrixXd(0, 1), Eigen::VectorXd(0));
  ASSERT_TRUE(s.solved);
  EXPECT_NEAR(s.value, 0.5, 1e-12);
  EXPECT_NEAR(s.a(0), 0.5, 1e-12);
  // Both hold the optimum, with equal weights: 1/2 (1) + 1/2 (-1) = 0, as in the box's interior.
  EXPECT_NEAR(s.lambda(0), 0.5, 1e-12);
  EXPECT_NEAR(s.lambda(1), 0.5, 1e-12);
}

TEST(MaxMinStep, AgreesWithEveryVertexOfSmallRandomPrograms) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int m = 1 + trial % 3, k = 1 + trial % 5, r = trial % 4;
    // Scales from 1e-9 to 1: the polish's trust region shrinks that far.
    const double scale = std::pow(10.0, -9.0 * unit(rng));
    Eigen::MatrixXd G(m, k), A(r, m);
    Eigen::VectorXd c(k), b(r), lower(m), upper(m);
    for (int j = 0; j < m; ++j) {
      lower(j) = -scale * unit(rng);
      upper(j) = scale * unit(rng);
      if (trial % 7 == 0 && j == 0) lower(j) = upper(j) = 0.0;  // a fixed coordinate
    }
    for (int f = 0; f < k; ++f) {
      for (int j = 0; j < m; ++j) G(j, f) = normal(rng);
      c(f) = f == 0 ? 0.0 : scale * std::abs(normal(rng));
    }
    for (int q = 0; q < r; ++q) {
      for (int j = 0; j < m; ++j) A(q, j) = normal(rng);
      b(q) = scale * unit(rng) * 0.5;
    }
    const MaxMinStep s = SolveMaxMinStep(G, c, lower, upper, A, b);
    ASSERT_TRUE(s.solved) << "trial " << trial << ": " << s.message;
    const double expected = VertexEnumeration(G, c, lower, upper, A, b, 1e-12 * scale);
    EXPECT_NEAR(s.value, expected, 1e-9 * scale) << "trial " << trial;
    // The step is feasible and its value is the model's at the step.
    for (int j = 0; j < m; ++j) {
      EXPECT_GE(s.a(j), lower(j));
      EXPECT_LE(s.a(j), upper(j));
    }
    if (r > 0) {
      EXPECT_LE(((A * s.a) - b).maxCoeff(), 1e-9 * scale) << "trial " << trial;
    }
    EXPECT_DOUBLE_EQ(s.value, (c + G.transpose() * s.a).minCoeff());
    // The multipliers weigh the functions that hold the optimum: they sum to 1, and only a
    // function at the least value has weight (complementary slackness).
    ASSERT_EQ(s.lambda.size(), k);
    EXPECT_NEAR(s.lambda.sum(), 1.0, 1e-12) << "trial " << trial;
    for (int f = 0; f < k; ++f) {
      EXPECT_GE(s.lambda(f), 0.0);
      if (s.lambda(f) > 1e-9) {
        EXPECT_NEAR(c(f) + G.col(f).dot(s.a), s.value, 1e-9 * scale) << "trial " << trial;
      }
    }
  }
}

TEST(MaxMinStep, IsTheSameOnManyThreadsAtOnce) {
  Eigen::MatrixXd G(3, 4);
  G << 1, -2, 0.5, 3, -1, 0.25, 2, -0.5, 0.1, 0.2, -0.3, 1;
  const Eigen::VectorXd c = Eigen::VectorXd::LinSpaced(4, 0.0, 0.3);
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(3, -0.2), upper = -lower;
  const Eigen::MatrixXd A(0, 3);
  const Eigen::VectorXd b(0);
  const MaxMinStep one = SolveMaxMinStep(G, c, lower, upper, A, b);
  std::vector<double> values(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      double v = 0.0;
      for (int i = 0; i < 200; ++i) v = SolveMaxMinStep(G, c, lower, upper, A, b).value;
      values[t] = v;
    });
  }
  for (std::thread& t : threads) t.join();
  for (const double v : values) EXPECT_EQ(v, one.value);
}

}  // namespace
}  // namespace trigrasp::internal
