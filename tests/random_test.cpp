// random.h: the streams of a seed are reproducible and distinct, and each helper draws from the
// distribution it names (moments and counts within a few standard errors of a fixed seed's draws).
#include "trigrasp/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

namespace trigrasp {
namespace {

constexpr int kDraws = 200000;

TEST(StreamRng, TheSameSeedAndStreamGiveTheSameSequence) {
  Rng a = StreamRng(7, 3), b = StreamRng(7, 3);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a(), b()) << "draw " << i;
}

TEST(StreamRng, NeighbouringSeedsAndStreamsGiveUnrelatedSequences) {
  // The first draws of 50 seeds x 50 streams are all distinct, and a stream's second draw is no
  // neighbouring stream's first (a generator seeded by seed + stream would repeat both).
  std::set<std::uint64_t> first;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    for (std::uint64_t stream = 0; stream < 50; ++stream) first.insert(StreamRng(seed, stream)());
  }
  EXPECT_EQ(first.size(), 2500u);
  EXPECT_NE(StreamRng(1, 2)(), StreamRng(2, 1)());
  // Each output bit is set in about half of the first draws.
  for (int bit = 0; bit < 64; bit += 7) {
    int set = 0;
    for (const std::uint64_t x : first) set += (x >> bit) & 1;
    EXPECT_NEAR(set, 1250, 5 * std::sqrt(2500 * 0.25)) << "bit " << bit;
  }
}

TEST(Uniform01, DrawsMultiplesOfTwoToTheMinus53InTheUnitIntervalUniformly) {
  Rng rng = StreamRng(11, 0);
  double sum = 0.0, sum2 = 0.0;
  std::vector<int> deciles(10, 0);
  for (int i = 0; i < kDraws; ++i) {
    const double u = Uniform01(rng);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ASSERT_EQ(std::ldexp(u, 53), std::floor(std::ldexp(u, 53)));  // 53 bits, exactly
    sum += u;
    sum2 += u * u;
    ++deciles[static_cast<int>(10.0 * u)];
  }
  // Mean 1/2 and variance 1/12, within 5 standard errors.
  EXPECT_NEAR(sum / kDraws, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / kDraws));
  EXPECT_NEAR(sum2 / kDraws - (sum / kDraws) * (sum / kDraws), 1.0 / 12.0, 5e-3);
  for (const int n : deciles) EXPECT_NEAR(n, kDraws / 10, 5 * std::sqrt(kDraws * 0.09));
}

TEST(UniformInt, DrawsEveryValueOfTheRangeEquallyOften) {
  Rng rng = StreamRng(12, 0);
  EXPECT_EQ(UniformInt(rng, 1), 0);
  for (const int n : {2, 3, 7, 10}) {
    std::vector<int> count(n, 0);
    for (int i = 0; i < kDraws; ++i) {
      const int k = UniformInt(rng, n);
      ASSERT_GE(k, 0);
      ASSERT_LT(k, n);
      ++count[k];
    }
    const double p = 1.0 / n;
    for (int k = 0; k < n; ++k) {
      EXPECT_NEAR(count[k], kDraws * p, 5 * std::sqrt(kDraws * p * (1 - p))) << k << " of " << n;
    }
  }
  // A range near the int limit: its upper half is drawn as often as its lower.
  int upper = 0;
  for (int i = 0; i < 10000; ++i) upper += UniformInt(rng, 2147483647) >= 1073741824 ? 1 : 0;
  EXPECT_NEAR(upper, 5000, 5 * std::sqrt(10000 * 0.25));
}

TEST(StandardNormal, HasMeanZeroVarianceOneAndNormalTails) {
  Rng rng = StreamRng(13, 0);
  double sum = 0.0, sum2 = 0.0;
  int beyond_2 = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double z = StandardNormal(rng);
    ASSERT_TRUE(std::isfinite(z));
    sum += z;
    sum2 += z * z;
    beyond_2 += std::abs(z) > 2.0 ? 1 : 0;
  }
  EXPECT_NEAR(sum / kDraws, 0.0, 5.0 / std::sqrt(kDraws));
  EXPECT_NEAR(sum2 / kDraws, 1.0, 5.0 * std::sqrt(2.0 / kDraws));
  const double p = std::erfc(2.0 / std::sqrt(2.0));  // P(|Z| > 2) = 0.0455
  EXPECT_NEAR(beyond_2, kDraws * p, 5 * std::sqrt(kDraws * p * (1 - p)));
}

}  // namespace
}  // namespace trigrasp
