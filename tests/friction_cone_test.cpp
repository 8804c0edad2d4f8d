#include "trigrasp/grasp/friction_cone.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "trigrasp/error.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

Eigen::Vector3d RandomUnit(Rng& rng) {
  Eigen::Vector3d v(StandardNormal(rng), StandardNormal(rng), StandardNormal(rng));
  return v.normalized();
}

TEST(TangentFrame, IsRightHandedOrthonormalAndDeterministic) {
  Rng rng(11);
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::Vector3d n =
        trial < 6 ? Eigen::Vector3d::Unit(trial % 3) * (trial < 3 ? 1 : -1) : RandomUnit(rng);
    Eigen::Vector3d t1, t2, u1, u2;
    TangentFrame(n, &t1, &t2);
    EXPECT_NEAR(t1.norm(), 1.0, 1e-14);
    EXPECT_NEAR(t2.norm(), 1.0, 1e-14);
    EXPECT_NEAR(t1.dot(n), 0.0, 1e-14);
    EXPECT_NEAR(t2.dot(n), 0.0, 1e-14);
    EXPECT_NEAR(t1.dot(t2), 0.0, 1e-14);
    EXPECT_LT((t1.cross(t2) - n).norm(), 1e-14);
    TangentFrame(n, &u1, &u2);
    EXPECT_EQ(t1, u1);
    EXPECT_EQ(t2, u2);
  }
}

TEST(TangentFrame, UsesTheAxisLeastAlignedWithTheNormal) {
  // n = e_z: the least aligned axis is e_x (first of the ties), t1 = e_z x e_x = e_y.
  Eigen::Vector3d t1, t2;
  TangentFrame(Eigen::Vector3d::UnitZ(), &t1, &t2);
  EXPECT_LT((t1 - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((t2 - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-15);
}

TEST(FrictionCone, EdgesMakeTheFrictionAngleWithTheNormal) {
  Rng rng(3);
  for (double mu : {0.0, 0.1, 0.5, 1.0, 2.5}) {
    for (int m : {3, 4, 8, 17}) {
      const Eigen::Vector3d n = RandomUnit(rng);
      const Eigen::Matrix3Xd d = FrictionCone(n, mu, m);
      ASSERT_EQ(d.cols(), m);
      for (int j = 0; j < m; ++j) {
        EXPECT_NEAR(d.col(j).dot(n), 1.0, 1e-14) << "normal component is 1";
        const double angle = std::acos(std::clamp(d.col(j).normalized().dot(n), -1.0, 1.0));
        EXPECT_NEAR(angle, std::atan(mu), 1e-7) << "mu " << mu << " m " << m << " j " << j;
        EXPECT_NEAR((d.col(j) - n).norm(), mu, 1e-14);
      }
    }
  }
}

TEST(FrictionCone, EdgesAreEvenlySpacedCounterClockwiseFromT1) {
  Rng rng(5);
  const double mu = 0.7;
  for (int m : {3, 5, 8, 12}) {
    const Eigen::Vector3d n = RandomUnit(rng);
    Eigen::Vector3d t1, t2;
    TangentFrame(n, &t1, &t2);
    const Eigen::Matrix3Xd d = FrictionCone(n, mu, m);
    // Edge 0 lies along t1; every edge is the previous one turned by 2 pi / m about n.
    EXPECT_LT((d.col(0) - (n + mu * t1)).norm(), 1e-14);
    const Eigen::AngleAxisd turn(2.0 * M_PI / m, n);
    for (int j = 0; j < m; ++j) {
      const Eigen::Vector3d next = turn * (d.col(j) - n) + n;
      EXPECT_LT((next - d.col((j + 1) % m)).norm(), 1e-13) << "m " << m << " j " << j;
      const double a = std::atan2((d.col(j) - n).dot(t2), (d.col(j) - n).dot(t1));
      const double expected = 2.0 * M_PI * j / m;
      EXPECT_NEAR(std::remainder(a - expected, 2.0 * M_PI), 0.0, 1e-13);
    }
  }
}

// Written into the force rows of a wrench matrix, the edges have the same bits, and the torque
// rows are left alone.
TEST(FrictionCone, WritesTheSameEdgesIntoABlock) {
  Rng rng(9);
  const Eigen::Vector3d n = RandomUnit(rng);
  Eigen::Matrix<double, 6, Eigen::Dynamic> W =
      Eigen::Matrix<double, 6, Eigen::Dynamic>::Constant(6, 8, 7.0);
  FrictionCone(n, 0.4, 8, W.topRows<3>());
  const Eigen::Matrix3Xd d = FrictionCone(n, 0.4, 8);
  for (int j = 0; j < 8; ++j) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(W(k, j), d(k, j));
    for (int k = 3; k < 6; ++k) EXPECT_EQ(W(k, j), 7.0);
  }
  Eigen::Matrix<double, 6, Eigen::Dynamic> wrong(6, 5);
  EXPECT_THAT([&] { FrictionCone(n, 0.4, 8, wrong.topRows<3>()); },
              ThrowsMessage<InputError>(HasSubstr("friction cone: 5 columns for 8 edges")));
}

TEST(FrictionCone, RejectsBadArguments) {
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  EXPECT_THAT([&] { FrictionCone(n, -0.1, 8); },
              ThrowsMessage<InputError>(HasSubstr("mu must be in [0, 100], got -0.1")));
  EXPECT_THAT([&] { FrictionCone(n, std::nan(""), 8); },
              ThrowsMessage<InputError>(HasSubstr("mu must be in [0, 100], got nan")));
  EXPECT_THAT([&] { FrictionCone(n, 0.5, 2); },
              ThrowsMessage<InputError>(HasSubstr("m must be in [3, 256], got 2")));
  EXPECT_THAT([&] { FrictionCone(Eigen::Vector3d(0, 0, 2), 0.5, 8); },
              ThrowsMessage<InputError>(HasSubstr("normal must have unit length, got [0, 0, 2]")));
}

}  // namespace
}  // namespace trigrasp
