// Planar geometry (core/src/geometry2d.cpp): hulls, containment, areas and clipping.
#include "etalon/core/geometry2d.h"

#include <gtest/gtest.h>

#include "etalon/core/rng.h"

namespace etalon {
namespace {

TEST(Geometry2d, HullOfASquareWithInteriorAndCollinearPoints) {
  const std::vector<Vec2> pts = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.5, 0}, {0, 0}, {0.2, 0.7}};
  const std::vector<Vec2> h = ConvexHull(pts);
  ASSERT_EQ(h.size(), 4u);  // interior, repeated and collinear points dropped
  EXPECT_EQ(h[0], Vec2(0, 0));
  EXPECT_EQ(h[1], Vec2(1, 0));  // counter-clockwise
  EXPECT_DOUBLE_EQ(PolygonArea(h), 1.0);
}

TEST(Geometry2d, RandomPointsLieInTheirHull) {
  constexpr std::uint64_t kSeed = 77;
  Rng rng(kSeed);
  std::vector<Vec2> pts;
  for (int i = 0; i < 200; ++i) pts.push_back({rng.Uniform(-3, 3), rng.Uniform(-1, 2)});
  const std::vector<Vec2> h = ConvexHull(pts);
  for (const Vec2& p : pts) EXPECT_TRUE(InsideConvex(h, p, 1e-12)) << "seed " << kSeed;
  EXPECT_FALSE(InsideConvex(h, {10, 10}, 0.0));
  EXPECT_LE(PolygonArea(h), 18.0);
}

TEST(Geometry2d, ClipToRect) {
  const std::vector<Vec2> tri = {{-1, 0}, {3, 0}, {-1, 4}};
  const std::vector<Vec2> c = ClipToRect(tri, 0, 0, 1, 1);
  EXPECT_DOUBLE_EQ(PolygonArea(c), 1.0);  // the unit square lies inside the triangle
  EXPECT_TRUE(ClipToRect(tri, 5, 5, 6, 6).empty());
  EXPECT_DOUBLE_EQ(PolygonArea(ClipToRect(tri, -10, -10, 10, 10)), 8.0);
}

}  // namespace
}  // namespace etalon
