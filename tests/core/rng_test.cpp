// The seeded random source (core/src/rng.cpp): bit-exact streams, ranges and moments.
#include "etalon/core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace etalon {
namespace {

constexpr std::uint64_t kSeed = 20261218;

TEST(Rng, StreamIsTheStandardMersenneTwister) {
  // The standard fixes mt19937_64's 10000th value for the default seed 5489.
  Rng rng(5489u);
  std::uint64_t v = 0;
  for (int i = 0; i < 10000; ++i) v = rng.Next();
  EXPECT_EQ(v, 9981545732273789042ull);
}

TEST(Rng, SameSeedSameNumbers) {
  Rng a(kSeed), b(kSeed), c(kSeed + 1);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.Normal();
    EXPECT_EQ(x, b.Normal()) << "seed " << kSeed;
    differs = differs || x != c.Normal();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, RangesAndMoments) {
  Rng rng(kSeed);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  std::set<int> seen;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0) << "seed " << kSeed;
    ASSERT_LT(u, 1.0) << "seed " << kSeed;
    const int k = rng.UniformInt(-2, 3);
    ASSERT_GE(k, -2);
    ASSERT_LE(k, 3);
    seen.insert(k);
    const double z = rng.Normal();
    sum += z;
    sum2 += z * z;
  }
  EXPECT_EQ(seen.size(), 6u);
  EXPECT_NEAR(sum / n, 0.0, 0.01) << "seed " << kSeed;
  EXPECT_NEAR(sum2 / n, 1.0, 0.01) << "seed " << kSeed;
}

TEST(Rng, SplitMix64AndStreamSeeds) {
  // The first output of the SplitMix64 generator started at 0 (the reference implementation).
  EXPECT_EQ(SplitMix64(0), 0xE220A8397B1DCDAFull);
  std::set<std::uint64_t> seeds;
  for (std::uint64_t kind = 0; kind < 3; ++kind)
    for (std::uint64_t k = 0; k < 10; ++k)
      for (std::uint64_t s = 0; s < 4; ++s) seeds.insert(StreamSeed(kSeed, kind, k, s));
  EXPECT_EQ(seeds.size(), 120u);
  EXPECT_EQ(StreamSeed(kSeed, 1, 2, 3), StreamSeed(kSeed, 1, 2, 3));
}

}  // namespace
}  // namespace etalon
