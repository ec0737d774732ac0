// Numerical-robustness acceptance of the primitive kernels (docs/numerics.md), 3: near-degenerate
// quadrics — flat ellipsoids, long thin cylinders, needle cones, tiny-coefficient quadrics, hyperboloids
// close to a cone — through the stress comparison against the long-double reference (10⁵ rays each,
// randomly placed; tests/renderer/support/). The exact checks of the quadric's representation are in
// primitive_test.cpp.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "etalon/renderer/primitive.h"
#include "etalon/renderer/shapes.h"
#include "renderer/support/ray_comparison.h"

namespace etalon::stress {
namespace {

void ExpectStats(const char* name, const Stats& st, const Bounds& bnd) {
  std::printf(
      "DEGENERATE %-28s rays %lld hits %lld ends %lld | t rel err max %.2e p99.9 %.2e | cond max %.1f eps | "
      "normal cond max %.1f eps | disagree %lld+%lld, max delta %.2e | %lld ends checked by sensitivity (max ratio "
      "%.3g, "
      "%lld near an event)\n",
      name, static_cast<long long>(st.rays), static_cast<long long>(st.hits), static_cast<long long>(st.ends),
      Max(st.errT), Quantile(st.errT, 0.999), Max(st.errTcond), Max(st.errNcond),
      static_cast<long long>(st.disagreeCount), static_cast<long long>(st.disagreeSurf), st.maxDelta,
      static_cast<long long>(st.sensitivityChecked), st.maxSensRatio, static_cast<long long>(st.nearEventEnds));
  std::printf("  worst t (cond-normalised %.3g): %s\n  worst normal (cond-normalised %.3g): %s\n", st.worstTcond,
              st.worstTcondAt.c_str(), st.worstNcond, st.worstNcondAt.c_str());
  for (const std::string& f : st.failures) ADD_FAILURE() << name << ": " << f;
  EXPECT_GT(st.hits, st.rays / 10) << name;
  EXPECT_EQ(st.nonFinite, 0) << name;
  EXPECT_EQ(st.outOfBounds, 0) << name;
  EXPECT_EQ(st.unexplained, 0) << name;
  EXPECT_LE(Max(st.errTwc), bnd.errTwc) << name;
  EXPECT_LE(st.maxSensRatio, bnd.sensitivity) << name;
  EXPECT_LE(Max(st.errNcond), bnd.errNcond) << name;
  EXPECT_LE(st.maxDelta, bnd.delta) << name;
}

class NearDegenerate : public testing::TestWithParam<int> {};

TEST_P(NearDegenerate, AgainstLongDoubleReference) {
  const int which = GetParam();
  const char* name = DegenerateName(which);
  SCOPED_TRACE(fmt::format("seed {:#x}, '{}'", kSeed, name));
  const Bounds bnd;
  const Stats st = RunCases(
      name, [which](Case& cs, Rng& rng) { MakeDegenerate(which, cs, rng); }, 100, 1000, bnd,
      [which](int i) { return DegenerateSeed(which, i); });
  ExpectStats(name, st, bnd);
}

INSTANTIATE_TEST_SUITE_P(NearDegenerateQuadrics, NearDegenerate, testing::Range(0, kDegenerateCount));

}  // namespace
}  // namespace etalon::stress
