// trigrasp/internal/hull_facets.h, the quality module's offer to the planner: the support function
// against brute force, and Q with the facets near the nearest one in the wrenches' own units at any
// scale (the evaluation runs on a power-of-two scaled copy and is scaled back).
#include "trigrasp/internal/hull_facets.h"

#include <gtest/gtest.h>

#include <cmath>

#include "trigrasp/quality/quality.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

// n contacts of 8 wrenches each, entries uniform in [-1, 1): with 40 of them the origin is inside.
Wrenches RandomWrenches(Rng& rng, int n) {
  Wrenches W(6, 8 * n);
  for (Eigen::Index c = 0; c < W.cols(); ++c) {
    for (int k = 0; k < 6; ++k) W(k, c) = 2.0 * Uniform01(rng) - 1.0;
  }
  return W;
}

Wrench RandomUnit(Rng& rng) {
  Wrench u;
  for (int k = 0; k < 6; ++k) u(k) = StandardNormal(rng);
  return u.normalized();
}

TEST(HullSupport, IsTheLargestDotProductOverTheMetricsHull) {
  Rng rng = StreamRng(41, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Wrenches W = RandomWrenches(rng, 1 + trial % 5);
    const Wrench u = RandomUnit(rng);
    // The convex hull of the columns: the best column. The Minkowski sum of the groups: the sum
    // of each group's best column.
    double l1 = -INFINITY, linf = 0.0;
    for (Eigen::Index g = 0; g < W.cols(); g += 8) {
      double group = -INFINITY;
      for (Eigen::Index c = g; c < g + 8; ++c) group = std::max(group, u.dot(W.col(c)));
      l1 = std::max(l1, group);
      linf += group;
    }
    EXPECT_EQ(internal::HullSupport(W, u, Metric::kL1, 8), l1);
    EXPECT_NEAR(internal::HullSupport(W, u, Metric::kLinf, 8), linf, 1e-12 * W.cols());
  }
}

TEST(QualityWithFacetsNear, GivesQAndTheNearFacetsInTheWrenchesUnitsAtAnyScale) {
  Rng rng = StreamRng(41, 2);
  QualityOptions options;
  options.group_size = 8;
  int with_near = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Wrenches W = RandomWrenches(rng, 5);
    internal::FacetsNearNearest base;
    const QualityResult r = internal::QualityWithFacetsNear(W, options, 0.5, 8, &base);
    ASSERT_GT(r.q, 0.0);
    EXPECT_EQ(r.q, EvaluateQuality(W, options).q);
    ASSERT_EQ(base.normals.size(), base.offsets.size());
    ASSERT_LE(base.offsets.size(), 8u);
    with_near += base.offsets.size() > 1 ? 1 : 0;
    for (std::size_t f = 0; f < base.offsets.size(); ++f) {
      // Each a facet of the hull: its plane supports the hull at its offset, within the width.
      EXPECT_NEAR(base.normals[f].norm(), 1.0, 1e-12);
      EXPECT_NEAR(internal::HullSupport(W, base.normals[f], Metric::kL1, 8), base.offsets[f], 1e-9);
      EXPECT_GE(base.offsets[f], r.q - 1e-12);
      EXPECT_LE(base.offsets[f], r.q + 0.5 + 1e-12);
      if (f > 0) {
        EXPECT_GE(base.offsets[f], base.offsets[f - 1]);  // nearest first
      }
    }
    // The same set scaled by 2^s: Q, the offsets (and the width asked) scale by 2^s exactly, the
    // normals stay.
    for (const int s : {-600, -40, 40, 600}) {
      internal::FacetsNearNearest scaled;
      const QualityResult rs = internal::QualityWithFacetsNear(std::ldexp(1.0, s) * W, options,
                                                               std::ldexp(0.5, s), 8, &scaled);
      EXPECT_EQ(rs.q, std::ldexp(r.q, s)) << s;
      ASSERT_EQ(scaled.offsets.size(), base.offsets.size()) << s;
      for (std::size_t f = 0; f < base.offsets.size(); ++f) {
        EXPECT_EQ(scaled.offsets[f], std::ldexp(base.offsets[f], s)) << s;
        EXPECT_EQ(scaled.normals[f], base.normals[f]) << s;
      }
    }
    // Width 0 asks for no facets.
    internal::FacetsNearNearest none;
    EXPECT_EQ(internal::QualityWithFacetsNear(W, options, 0.0, 8, &none).q, r.q);
    EXPECT_TRUE(none.normals.empty());
    EXPECT_TRUE(none.offsets.empty());
  }
  EXPECT_GT(with_near, 10);  // the sets do have facets near the nearest
}

}  // namespace
}  // namespace trigrasp
