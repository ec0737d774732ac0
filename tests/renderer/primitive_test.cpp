#include "etalon/renderer/primitive.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "etalon/core/error.h"
#include "etalon/renderer/shapes.h"

namespace etalon {
namespace {

TEST(SolveQuadratic, NoCancellationForWidelySeparatedRoots) {
  // Roots 1e-9 and 1e9 of t² − (1e9 + 1e-9) t + 1 = 0, i.e. a = 1, b = −(1e9 + 1e-9)/2, c = 1.
  double t0, t1;
  ASSERT_EQ(SolveQuadratic(1, -0.5 * (1e9 + 1e-9), 1, t0, t1), 2);
  EXPECT_NEAR(t0 / 1e-9, 1.0, 1e-12);
  EXPECT_NEAR(t1 / 1e9, 1.0, 1e-12);
}

TEST(SolveQuadratic, TangentIsAMiss) {
  double t0, t1;
  EXPECT_EQ(SolveQuadratic(1, -1, 1, t0, t1), 0);  // (t − 1)² = 0
}

TEST(SolveQuadratic, LinearWhenLeadingCoefficientVanishes) {
  double t0, t1;
  ASSERT_EQ(SolveQuadratic(0, 1, -4, t0, t1), 1);  // 2t − 4 = 0
  EXPECT_DOUBLE_EQ(t0, 2);
}

TEST(Primitive, SphereHitPointsAndNormals) {
  Primitive s = MakeSphere({0, 0, 0}, 2);
  SpanList out;
  s.Intersect(Ray{{0, 0, -10}, {0, 0, 1}}, 0, 100, out);
  ASSERT_EQ(out.size(), 1);
  EXPECT_NEAR(out[0].in.t, 8, 1e-12);
  EXPECT_NEAR(out[0].out.t, 12, 1e-12);
  const Vec3 n = s.OutwardNormal(out[0].in.surf, {0, 0, -2});
  EXPECT_NEAR(glm::length(n - Vec3(0, 0, -1)), 0, 1e-12);
}

TEST(Primitive, TangentRayMissesSphere) {
  Primitive s = MakeSphere({0, 0, 0}, 1);
  SpanList out;
  s.Intersect(Ray{{1, 0, -5}, {0, 0, 1}}, 0, 100, out);
  EXPECT_TRUE(out.empty());
}

TEST(Primitive, RayLyingInAFacePlaneIsAMiss) {
  Primitive b = MakeBox({0, 0, 0}, {1, 1, 1});
  SpanList out;
  b.Intersect(Ray{{-1, 0.5, 1}, {1, 0, 0}}, 0, 100, out);  // in the top face's plane z = 1
  EXPECT_TRUE(out.empty());
}

TEST(Primitive, CubeDiagonalGivesTwoPoints) {
  // §3.3.1: a ray along the cube's diagonal meets all six planes at two points only.
  Primitive b = MakeBox({0, 0, 0}, {1, 1, 1});
  SpanList out;
  b.Intersect(Ray{{-1, -1, -1}, glm::normalize(Vec3(1, 1, 1))}, 0, 100, out);
  ASSERT_EQ(out.size(), 1);
  EXPECT_NEAR(out[0].in.t, std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(out[0].out.t, 2 * std::sqrt(3.0), 1e-12);
}

TEST(Primitive, DoubleConeGivesTwoSpans) {
  Primitive d = MakeDoubleCone({0, 0, -1}, {0, 0, 1}, 1);
  SpanList out;
  d.Intersect(Ray{{0.5, 0, -5}, {0, 0, 1}}, 0, 100, out);  // |x| = 0.5: inside where |z| ≥ 0.5
  ASSERT_EQ(out.size(), 2);
  EXPECT_NEAR(out[0].in.t, 4, 1e-12);
  EXPECT_NEAR(out[0].out.t, 4.5, 1e-12);
  EXPECT_NEAR(out[1].in.t, 5.5, 1e-12);
  EXPECT_NEAR(out[1].out.t, 6, 1e-12);
}

TEST(Primitive, CylinderAlongItsAxis) {
  Primitive c = MakeCylinder({0, 0, 0}, {0, 0, 2}, 1);
  SpanList out;
  c.Intersect(Ray{{0.3, 0.2, -3}, {0, 0, 1}}, 0, 100, out);  // a = 0: the caps bound it
  ASSERT_EQ(out.size(), 1);
  EXPECT_NEAR(out[0].in.t, 3, 1e-12);
  EXPECT_NEAR(out[0].out.t, 5, 1e-12);
  EXPECT_EQ(out[0].in.surf, 0);  // the base cap
}

TEST(Primitive, PolygonHitInsideOnly) {
  Primitive p = MakePolygon({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  SpanList out;
  p.Intersect(Ray{{0.5, 0.5, 1}, {0, 0, -1}}, 0, 100, out);
  ASSERT_EQ(out.size(), 1);
  EXPECT_TRUE(out[0].IsThin());
  out.clear();
  p.Intersect(Ray{{1.5, 0.5, 1}, {0, 0, -1}}, 0, 100, out);
  EXPECT_TRUE(out.empty());
}

// §3.4.1–3.4.3: under any invertible affine map W (mirrors included), f'(W p) = f(p), so the inside
// sign and the outward normal are invariant.
TEST(Primitive, TransformPreservesInsideSignAndNormalOrientation) {
  const unsigned seed = 424242;
  SCOPED_TRACE(testing::Message() << "seed " << seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 1000; ++trial) {
    Affine w;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) w.L[i][j] = u(rng) + (i == j ? 1.5 * (u(rng) > 0 ? 1 : -1) : 0);
    if (std::fabs(glm::determinant(w.L)) < 0.1) continue;
    w.t = Vec3(u(rng), u(rng), u(rng)) * 10.0;
    const Primitive prims[] = {MakeCone({0, 0, 0}, 1, {0, 0, 2}, 0.3), MakeBox({-1, -1, -1}, {1, 2, 1}),
                               MakeEllipsoid({0.1, 0.2, 0.3}, {1, 2, 0.5})};
    for (const Primitive& p0 : prims) {
      Primitive p1 = p0;
      p1.Transform(w);
      for (int k = 0; k < 20; ++k) {
        const Vec3 x(u(rng) * 2, u(rng) * 2, u(rng) * 2);
        const int a = p0.Classify(x, 1e-9), b = p1.Classify(w.Apply(x), 1e-9);
        if (a != 0) {
          EXPECT_EQ(a, b) << "trial " << trial;
        }
      }
      if (p0.kind == PrimitiveKind::kQuadric) {
        // Quadric values are preserved exactly up to rounding.
        const Vec3 x(u(rng), u(rng), u(rng));
        EXPECT_NEAR(p0.quadric.Eval(x), p1.quadric.Eval(w.Apply(x)), 1e-9 * (1 + std::fabs(p0.quadric.Eval(x))));
      }
      // The outward normal maps to the outward normal: stepping along it leaves the solid.
      SpanList s;
      const Vec3 o = w.Apply(Vec3(0, 0, -10)), target = w.Apply(Vec3(0.05, 0.02, 0.5));
      const Ray ray{o, glm::normalize(target - o)};
      p1.Intersect(ray, 0, 1e9, s);
      if (!s.empty() && s[0].in.prim != kClipped) {
        const Vec3 hp = ray.At(s[0].in.t);
        const Vec3 n = p1.OutwardNormal(s[0].in.surf, hp);
        EXPECT_LT(glm::dot(n, ray.d), 0.0) << "trial " << trial;
      }
    }
  }
}

TEST(Shapes, DegenerateInputsAreRejected) {
  EXPECT_THROW(MakeSphere({0, 0, 0}, 0), InputError);
  EXPECT_THROW(MakeBox({0, 0, 0}, {1, 0, 1}), InputError);
  EXPECT_THROW(MakeCylinder({0, 0, 0}, {0, 0, 0}, 1), InputError);
  EXPECT_THROW(MakePolyhedron({{1, 0, 0, 0}, {-1, 0, 0, -1}, {0, 1, 0, 0}, {0, 0, 1, 0}}), InputError);  // empty
  EXPECT_THROW(MakePolygon({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}), InputError);                              // collinear
  EXPECT_THROW(MakePolygon({{0, 0, 0}, {1, 0, 0}, {1, 1, 0.5}, {0, 1, 0}}), InputError);                 // non-planar
  EXPECT_THROW(MakePolygon({{0, 0, 0}, {2, 0, 0}, {1, 0.3, 0}, {2, 2, 0}, {0, 2, 0}}), InputError);      // non-convex
}

TEST(Shapes, EllipsoidBoundsAreExact) {
  Primitive e = MakeEllipsoid({1, 2, 3}, {1, 2, 3});
  e.Transform(Affine{Mat3(1.0), Vec3(10, 0, 0)});
  EXPECT_NEAR(e.bounds.lo.x, 10, 1e-12);
  EXPECT_NEAR(e.bounds.hi.z, 6, 1e-12);
}

// Near-degenerate quadrics, exactly (their seeded stress: stress_near_degenerate_test.cpp).
TEST(NearDegenerateQuadrics, DenormalAndHugeCoefficientsAreNormalisedExactly) {
  // A sphere typed with coefficients 1e-310 (subnormal) or 1e300: MakeQuadric normalises by a power of
  // two, so the solid is the unit sphere exactly (1/1e-310 would overflow to inf and give NaNs).
  for (double scale : {1e-310, 1e-200, 1.0, 1e200, 1e300}) {
    SCOPED_TRACE(fmt::format("scale {}", scale));
    const Primitive q = MakeQuadric({-scale, -scale, -scale, 0, 0, 0, 0, 0, 0, scale}, {});
    SpanList s;
    q.Intersect(Ray{{0.6, 0, -5}, {0, 0, 1}}, 0, kInf, s);
    ASSERT_EQ(s.size(), 1);
    EXPECT_NEAR(s[0].in.t, 5 - 0.8, 1e-14);
    EXPECT_NEAR(s[0].out.t, 5 + 0.8, 1e-14);
    const Vec3 n = q.OutwardNormal(s[0].in.surf, {0.6, 0, -0.8});
    EXPECT_NEAR(glm::length(n - Vec3(0.6, 0, -0.8)), 0, 1e-15);
  }
}

// Why quadrics keep their own frame: baking a rotation into A (the old representation) moves the rim of
// a flat ellipsoid by ~ε·(aspect ratio)² of its size; the frame form keeps it to ~ε.
TEST(NearDegenerateQuadrics, BakedRotationWouldMisplaceAFlatEllipsoidsRim) {
  const double pi = 3.14159265358979323846;
  const Vec3 axis = glm::normalize(Vec3(1, 2, 3));
  const double ang = 0.7;
  const Mat3 Rm = RotationAbout(axis, ang);
  Primitive e = MakeEllipsoid({0, 0, 0}, {1, 1, 1e-6});
  e.Transform(Affine{Rm, Vec3(0.0)});
  Primitive baked = e;  // the same quadric with the rotation multiplied into A
  baked.quadric.A = glm::transpose(e.quadric.frame) * e.quadric.A * e.quadric.frame;
  baked.quadric.frame = Mat3(1.0);
  double errFrame = 0, errBaked = 0;
  for (int k = 0; k < 64; ++k) {
    // Rays in the ellipsoid's mid-plane aimed at its rim, whose exact distance is known.
    const double phi = 2 * pi * k / 64;
    const Vec3 dirLocal(std::cos(phi), std::sin(phi), 0);
    const Vec3 o = Rm * (3.0 * dirLocal), d = -(Rm * dirLocal);
    SpanList a, b;
    e.Intersect(Ray{o, d}, 0, kInf, a);
    baked.Intersect(Ray{o, d}, 0, kInf, b);
    ASSERT_EQ(a.size(), 1);
    errFrame = std::max(errFrame, std::fabs(a[0].in.t - 2.0));
    if (b.size() == 1)
      errBaked = std::max(errBaked, std::fabs(b[0].in.t - 2.0));
    else
      errBaked = std::max(errBaked, 1.0);
  }
  std::printf("flat ellipsoid rim error: frame form %.3g, baked rotation %.3g\n", errFrame, errBaked);
  EXPECT_LT(errFrame, 1e-14);
  EXPECT_GT(errBaked, 1e-7);  // documents the bug the frame form fixes
}

}  // namespace
}  // namespace etalon
