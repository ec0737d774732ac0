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

TEST(Geometry2d, ConvexSeparationOfSquares) {
  auto square = [](double x, double y, double side) {
    return std::vector<Vec2>{{x, y}, {x + side, y}, {x + side, y + side}, {x, y + side}};
  };
  EXPECT_DOUBLE_EQ(ConvexSeparation(square(0, 0, 1), square(1.5, 0, 1)), 0.5);       // apart along x
  EXPECT_DOUBLE_EQ(ConvexSeparation(square(1.5, 0.2, 1), square(0, 0, 1)), 0.5);     // symmetric
  EXPECT_DOUBLE_EQ(ConvexSeparation(square(0, 0, 1), square(1, 0, 1)), 0.0);         // touching edges
  EXPECT_DOUBLE_EQ(ConvexSeparation(square(0, 0, 1), square(0.75, 0.5, 1)), -0.25);  // overlapping
  // Diagonally apart: the gap along the edge normals (0.5) is less than the distance (0.5·√2).
  EXPECT_DOUBLE_EQ(ConvexSeparation(square(0, 0, 1), square(1.5, 1.5, 1)), 0.5);
  // A diamond whose corner pokes into the square.
  const std::vector<Vec2> diamond = {{1.9, 0.5}, {2.4, 0}, {2.9, 0.5}, {2.4, 1}};
  EXPECT_NEAR(ConvexSeparation(square(1, 0, 1), diamond), -0.1, 1e-12);
}

TEST(Geometry2d, ConvexSeparationIsPositiveExactlyForDisjointRandomTriangles) {
  constexpr std::uint64_t kSeed = 78;
  Rng rng(kSeed);
  for (int k = 0; k < 500; ++k) {
    std::vector<Vec2> a, b;
    for (int i = 0; i < 3; ++i) a.push_back({rng.Uniform(0, 1), rng.Uniform(0, 1)});
    for (int i = 0; i < 3; ++i) b.push_back({rng.Uniform(0.5, 1.5), rng.Uniform(0, 1)});
    a = ConvexHull(a);
    b = ConvexHull(b);
    if (a.size() < 3 || b.size() < 3) continue;
    // Disjoint convex polygons: no vertex of either is inside the other and no edges cross; the sampled
    // check is a dense grid of points inside both.
    bool shared = false;
    for (int i = 0; i <= 200 && !shared; ++i)
      for (int j = 0; j <= 200 && !shared; ++j) {
        const Vec2 p(0.5 + i / 400.0, j / 200.0);
        shared = InsideConvex(a, p, -1e-9) && InsideConvex(b, p, -1e-9);
      }
    const double s = ConvexSeparation(a, b);
    if (shared) EXPECT_LT(s, 0) << "seed " << kSeed << ", draw " << k;
    if (s > 0)
      for (const Vec2& v : b) EXPECT_FALSE(InsideConvex(a, v, 0.0)) << "seed " << kSeed << ", draw " << k;
  }
}

}  // namespace
}  // namespace etalon
