// Numerical-robustness acceptance of the primitive kernels (docs/numerics.md), 2: special rays — edges,
// vertices, the cube diagonal, tangents, rays in a face plane, along a cylinder axis, through a cone apex,
// denormal/tiny/huge/zero directions — with exact or analytic answers, and seeded sweeps around them.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "etalon/renderer/primitive.h"
#include "etalon/renderer/shapes.h"
#include "etalon/renderer/span.h"
#include "renderer/support/ld_math.h"
#include "renderer/support/random.h"

namespace etalon::stress {
namespace {

int CountSpans(const Primitive& p, const Ray& r, SpanList& s) {
  s.clear();
  p.Intersect(r, 0, kInf, s);
  for (const Span& x : s) {
    EXPECT_TRUE(std::isfinite(x.in.t));
    EXPECT_FALSE(std::isnan(x.out.t));
    EXPECT_LE(x.in.t, x.out.t);
  }
  return s.size();
}

TEST(SpecialRays, ThroughBoxEdgesAndVertices) {
  const Primitive b = MakeBox({0, 0, 0}, {1, 1, 1});
  SpanList s;
  // Diagonally through the edge x = y = 0 and out through the edge x = y = 1: one span, exact ends.
  ASSERT_EQ(CountSpans(b, Ray{{-1, -1, 0.5}, {1, 1, 0}}, s), 1);
  EXPECT_EQ(s[0].in.t, 1.0);
  EXPECT_EQ(s[0].out.t, 2.0);
  // Touching the edge x = 1, y = 0 only, or the vertex (1, 1, 1) only: a single point is a miss.
  EXPECT_EQ(CountSpans(b, Ray{{0, -1, 0.5}, {1, 1, 0}}, s), 0);
  EXPECT_EQ(CountSpans(b, Ray{{2, 0, 1}, {-1, 1, 0}}, s), 0);
  EXPECT_EQ(CountSpans(b, Ray{{2, 2, 0}, {-1, -1, 1}}, s), 0);
  // Through opposite vertices along the main diagonal, the cube's body diagonal (6 plane roots → 2 points).
  ASSERT_EQ(CountSpans(b, Ray{{-1, -1, -1}, {1, 1, 1}}, s), 1);
  EXPECT_EQ(s[0].in.t, 1.0);
  EXPECT_EQ(s[0].out.t, 2.0);
  for (int e = 0; e < 2; ++e) {
    const SpanEnd& x = e == 0 ? s[0].in : s[0].out;
    const Vec3 n = b.OutwardNormal(x.surf, {1.0 * e, 1.0 * e, 1.0 * e});
    EXPECT_EQ(glm::length(n), 1.0);
    EXPECT_EQ(glm::dot(n, Vec3(1, 1, 1)) > 0, e == 1);  // entering faces face the ray, exit faces away
  }
  // Random rays through exact points of every edge and vertex: at most one span, never NaN, and the
  // edge point is one of its ends to rounding.
  SCOPED_TRACE(fmt::format("seed {:#x}", kSeed));
  Rng rng(kSeed);
  int spans = 0;
  for (int i = 0; i < 20000; ++i) {
    Vec3 p(static_cast<double>(rng.U()), static_cast<double>(rng.U()), static_cast<double>(rng.U()));
    const int free = rng.I(4);  // 0–2: an edge along that axis; 3: a vertex
    for (int a = 0; a < 3; ++a)
      if (a != free) p[a] = static_cast<double>(rng.I(2));
    const Vec3 d = ToD(rng.UnitVec());
    const Ray r{p - 2.0 * d, d};
    const int n = CountSpans(b, r, s);
    ASSERT_LE(n, 1) << "edge point " << p.x << " " << p.y << " " << p.z;
    spans += n;
    if (n == 1) {  // the edge point is where the ray enters or leaves, to rounding ~ε·|o|/|cos θ|
      const bool atIn = std::fabs(s[0].in.t - 2.0) < std::fabs(s[0].out.t - 2.0);
      const SpanEnd& x = atIn ? s[0].in : s[0].out;
      const double cosT = std::fabs(glm::dot(b.OutwardNormal(x.surf, p), d));
      EXPECT_LE(std::fabs(x.t - 2.0), 16 * kEps / cosT);
    }
  }
  EXPECT_GT(spans, 1000);
}

TEST(SpecialRays, CubeDiagonalUnderRotationAndScale) {
  SCOPED_TRACE(fmt::format("seed {:#x}", kSeed + 1));
  Rng rng(kSeed + 1);
  for (int i = 0; i < 1000; ++i) {
    Primitive b = MakeBox({-1, -1, -1}, {1, 1, 1});
    const M3 R = rng.Rotation();
    const double sc = static_cast<double>(rng.LogU(-3, 3));
    Affine w{ToGlm(R) * sc, ToD(rng.InBall()) * 1e3 * sc};
    b.Transform(w);
    const Vec3 c0 = w.Apply(Vec3(-1, -1, -1)), c1 = w.Apply(Vec3(1, 1, 1));
    const Vec3 d = c1 - c0;
    SpanList s;
    ASSERT_EQ(CountSpans(b, Ray{c0 - d, d}, s), 1) << i;
    EXPECT_NEAR(s[0].in.t, 1.0, 1e-12) << i;
    EXPECT_NEAR(s[0].out.t, 2.0, 1e-12) << i;
  }
}

TEST(SpecialRays, TangentRaysMiss) {
  SpanList s;
  // Sphere radius 5: the line x = 3, y = 4 touches it at (3, 4, 0); so does (3, 4) + t (−4, 3).
  const Primitive sp = MakeSphere({0, 0, 0}, 5);
  EXPECT_EQ(CountSpans(sp, Ray{{3, 4, -10}, {0, 0, 1}}, s), 0);
  EXPECT_EQ(CountSpans(sp, Ray{{3, 4, 0}, {-4, 3, 0}}, s), 0);
  EXPECT_EQ(CountSpans(sp, Ray{{3 + 8, 4 - 6, 0}, {-4, 3, 0}}, s), 0);
  // Just inside and outside: a hit and a miss.
  EXPECT_EQ(CountSpans(sp, Ray{{3, 3.999999, -10}, {0, 0, 1}}, s), 1);
  EXPECT_EQ(CountSpans(sp, Ray{{3, 4.000001, -10}, {0, 0, 1}}, s), 0);
  // Cylinder radius 5 about z: tangent across it, and lying on it along a generator.
  const Primitive cy = MakeCylinder({0, 0, -1}, {0, 0, 1}, 5);
  EXPECT_EQ(CountSpans(cy, Ray{{5, -10, 0.5}, {0, 1, 0}}, s), 0);
  EXPECT_EQ(CountSpans(cy, Ray{{3, 4, 0.5}, {-4, 3, 0}}, s), 0);
  EXPECT_EQ(CountSpans(cy, Ray{{3, 4, -5}, {0, 0, 1}}, s), 0);  // on the surface
  EXPECT_EQ(CountSpans(cy, Ray{{3, 3.999999, -5}, {0, 0, 1}}, s), 1);
}

// A ray lying exactly in a face plane: a miss for a lone box's max faces (inward normal −axis), a grazing
// hit along its min faces (inward normal +axis) — the tie-break that makes two boxes sharing the face
// claim the ray exactly once (no crack in their union; CubeGrid.RaysInSharedFacePlanesDoNotSeeThrough).
TEST(SpecialRays, RaysLyingInAFacePlane) {
  const Primitive b = MakeBox({0, 0, 0}, {1, 1, 1});
  SpanList s;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side)
      for (int dir = 0; dir < 2; ++dir) {
        // A ray in the face plane x_a = side, crossing the face's square along the next axis.
        Vec3 o(0.5), d(0.0);
        o[a] = side;
        o[(a + 1) % 3] = dir ? 2.0 : -1.0;
        d[(a + 1) % 3] = dir ? -1.0 : 1.0;
        SCOPED_TRACE(fmt::format("axis {} side {} dir {}", a, side, dir));
        const int n = CountSpans(b, Ray{o, d}, s);
        if (side == 1) {
          EXPECT_EQ(n, 0);
        } else {
          ASSERT_EQ(n, 1);
          EXPECT_EQ(s[0].in.t, 1.0);
          EXPECT_EQ(s[0].out.t, 2.0);
        }
        // The neighbouring box across that plane gives the complementary answer.
        Vec3 lo(0.0), hi(1.0);
        lo[a] = side == 1 ? 1.0 : -1.0;
        hi[a] = side == 1 ? 2.0 : 0.0;
        EXPECT_EQ(CountSpans(MakeBox(lo, hi), Ray{o, d}, s), 1 - n);
      }
  // Rotated and translated copies of two abutting boxes: the shared plane is claimed exactly once.
  SCOPED_TRACE(fmt::format("seed {:#x}", kSeed + 3));
  Rng rng(kSeed + 3);
  for (int i = 0; i < 2000; ++i) {
    Primitive b0 = MakeBox({-1, 0, 0}, {0, 1, 1}), b1 = MakeBox({0, 0, 0}, {1, 1, 1});
    const Affine w{ToGlm(rng.Rotation()), ToD(rng.InBall()) * 10.0};
    b0.Transform(w);
    b1.Transform(w);
    // A ray in the shared plane x = 0 (model frame), mapped exactly as the boxes were.
    const Vec3 o = w.Apply(Vec3(0, static_cast<double>(rng.U(0.3L, 0.7L)), -1));
    const Vec3 d = w.L * Vec3(0, static_cast<double>(rng.U(-0.1L, 0.1L)), 1);
    SpanList s1;
    const int n0 = CountSpans(b0, Ray{o, d}, s), n1 = CountSpans(b1, Ray{o, d}, s1);
    // Rounding leaves the ray in the plane, or crossing it at some t: the two boxes share the passage
    // from z = 0 to z = 1 (t = 1…2) without a gap, and never both miss it.
    ASSERT_GE(n0 + n1, 1) << i;
    double covered = 0;
    for (const SpanList* l : {&s, &s1})
      for (const Span& x : *l) covered += x.out.t - x.in.t;
    EXPECT_NEAR(covered, 1.0, 1e-12) << i;
  }
  const Primitive poly = MakePolygon({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  EXPECT_EQ(CountSpans(poly, Ray{{-1, 0.5, 0}, {1, 0, 0}}, s), 0);
}

TEST(SpecialRays, AlongACylindersAxis) {
  // a = 0 exactly for an axis-aligned cylinder, ~ε² for an oblique one: the caps bound the span.
  for (const Vec3 axis : {Vec3(0, 0, 1), glm::normalize(Vec3(1, 1, 1)), glm::normalize(Vec3(-3, 1e-3, 7))}) {
    SCOPED_TRACE(fmt::format("axis {} {} {}", axis.x, axis.y, axis.z));
    const Vec3 base(1, 2, 3);
    const Primitive c = MakeCylinder(base, base + 10.0 * axis, 0.5);
    const Vec3 perp = AnyPerpendicular(axis);
    SpanList s;
    for (const double off : {0.0, 0.3, 0.49}) {
      ASSERT_EQ(CountSpans(c, Ray{base - 5.0 * axis + off * perp, axis}, s), 1) << off;
      EXPECT_NEAR(s[0].in.t, 5, 1e-13);
      EXPECT_NEAR(s[0].out.t, 15, 1e-13);
      EXPECT_EQ(s[0].in.surf, 0);  // the base cap
      EXPECT_NEAR(glm::length(c.OutwardNormal(s[0].in.surf, base) + axis), 0, 1e-15);
      // From inside, along and against the axis.
      ASSERT_EQ(CountSpans(c, Ray{base + 3.0 * axis + off * perp, -axis}, s), 1);
      EXPECT_EQ(s[0].in.prim, kClipped);
      EXPECT_NEAR(s[0].out.t, 3, 1e-13);
    }
    EXPECT_EQ(CountSpans(c, Ray{base - 5.0 * axis + 0.51 * perp, axis}, s), 0);
  }
}

TEST(SpecialRays, ThroughAConesApex) {
  const Primitive cone = MakeCone({0, 0, 0}, 1, {0, 0, 1}, 0);
  SpanList s;
  // From above through the apex, inside the opening: enters at the apex, leaves at the base.
  ASSERT_EQ(CountSpans(cone, Ray{{-0.3, 0, 2}, {0.3, 0, -1}}, s), 1);
  EXPECT_NEAR(s[0].in.t, 1, 1e-15);
  EXPECT_NEAR(s[0].out.t, 2, 1e-15);
  // Along the axis.
  ASSERT_EQ(CountSpans(cone, Ray{{0, 0, 3}, {0, 0, -1}}, s), 1);
  EXPECT_NEAR(s[0].in.t, 2, 1e-15);
  EXPECT_NEAR(s[0].out.t, 3, 1e-15);
  // Outside the opening: touches the apex only — no span of positive length.
  EXPECT_EQ(CountSpans(cone, Ray{{-2, 0, 2}, {2, 0, -1}}, s), 0);
  // Random rays through the apex (to rounding): one span inside the opening, none of positive length
  // outside it. The rounded ray misses the apex by ~ε, so the top cap and the second nappe's root can
  // cross there and leave a sliver span (≤ 1e-12) beside the main one; the CSG's joinGap merges it.
  SCOPED_TRACE(fmt::format("seed {:#x}", kSeed + 2));
  Rng rng(kSeed + 2);
  int slivers = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 d = ToD(rng.UnitVec());
    const Ray r{Vec3(0, 0, 1) - 3.0 * d, d};
    int n = CountSpans(cone, r, s);
    ASSERT_LE(n, 2);
    if (n == 2) {
      ++slivers;
      EXPECT_LT(s[1].in.t - s[0].out.t, 1e-12);
      EXPECT_LT(std::min(s[0].out.t - s[0].in.t, s[1].out.t - s[1].in.t), 1e-12);
      SpanUnionAll(s, 1e-12);
      n = s.size();
      ASSERT_EQ(n, 1);
    }
    // Inside the opening (the half-angle is 45°), a ray from above or below passes the solid.
    const bool through = std::fabs(d.z) > std::sqrt(0.5) + 1e-9;
    if (through) {
      EXPECT_EQ(n, 1) << d.x << " " << d.y << " " << d.z;
    }
    if (n == 1 && !through) {
      EXPECT_LT(s[0].out.t - s[0].in.t, 1e-9) << d.x << " " << d.y << " " << d.z;
    }
  }
  std::printf("rays through a cone's apex: %d of 20000 with an ε-sliver beside the span\n", slivers);
  EXPECT_LT(slivers, 200);
  // The double cone: through the apex along the axis stays inside (the apex is a single point).
  const Primitive dc = MakeDoubleCone({0, 0, -1}, {0, 0, 1}, 1);
  ASSERT_EQ(CountSpans(dc, Ray{{0, 0, -3}, {0, 0, 1}}, s), 1);
  EXPECT_NEAR(s[0].in.t, 2, 1e-15);
  EXPECT_NEAR(s[0].out.t, 4, 1e-15);
}

TEST(SpecialRays, TinyHugeDenormalAndZeroDirections) {
  const Primitive prims[] = {MakeBox({-1, -1, -1}, {1, 1, 1}), MakeSphere({0, 0, 0}, 1),
                             MakeCylinder({0, 0, -1}, {0, 0, 1}, 1), MakeCone({0, 0, -1}, 1, {0, 0, 1}, 0),
                             MakePolygon({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}})};
  const Vec3 o(0.1, 0.2, -5);
  const Vec3 dir = glm::normalize(Vec3(0.01, -0.02, 1));
  for (const Primitive& p : prims) {
    SCOPED_TRACE(fmt::format("primitive {} of box, sphere, cylinder, cone, polygon", &p - prims));
    SpanList ref, s;
    p.Intersect(Ray{o, dir}, 0, kInf, ref);
    ASSERT_EQ(ref.size(), 1);
    // The same ray with |d| scaled by 2^±1000, 1e±300, 1e-310 (subnormal): t scales, distances agree.
    for (const double k : {0x1p-1000, 1e-300, 1e-310, 1e-320, 1e300, 0x1p1000}) {
      SCOPED_TRACE(fmt::format("|d| scale {}", k));
      s.clear();
      p.Intersect(Ray{o, dir * k}, 0, kInf, s);
      const bool representable = std::isfinite(ref[0].out.t / k) && std::isnormal(dir.z * k);
      if (!representable) {
        for (const Span& x : s) EXPECT_TRUE(std::isfinite(x.in.t));
        continue;
      }
      ASSERT_EQ(s.size(), 1);
      EXPECT_NEAR(s[0].in.t * k, ref[0].in.t, 1e-13 * ref[0].in.t);
      EXPECT_NEAR(s[0].out.t * k, ref[0].out.t, 1e-13 * ref[0].out.t);
    }
    // Subnormal components beside normal ones behave like zeros.
    s.clear();
    p.Intersect(Ray{o, Vec3(4e-320, -1e-310, 1)}, 0, kInf, s);
    SpanList z;
    p.Intersect(Ray{o, Vec3(0, 0, 1)}, 0, kInf, z);
    ASSERT_EQ(s.size(), z.size());
    for (int i = 0; i < s.size(); ++i) EXPECT_NEAR(s[i].in.t, z[i].in.t, 1e-14);
    // A zero direction: the whole window from inside a solid, nothing from outside; NaN/inf: nothing.
    s.clear();
    p.Intersect(Ray{{0.1, 0.2, -0.3}, Vec3(0.0)}, 0, 7, s);
    if (p.kind == PrimitiveKind::kPolygon) {
      EXPECT_EQ(s.size(), 0);
    } else {
      ASSERT_EQ(s.size(), 1);
      EXPECT_EQ(s[0].in.prim, kClipped);
      EXPECT_EQ(s[0].out.prim, kClipped);
      EXPECT_EQ(s[0].in.t, 0);
      EXPECT_EQ(s[0].out.t, 7);
    }
    s.clear();
    p.Intersect(Ray{o, Vec3(0.0)}, 0, kInf, s);
    EXPECT_EQ(s.size(), 0);
    for (const Vec3 bad : {Vec3(std::nan(""), 0, 1), Vec3(kInf, 0, 1), Vec3(0, -kInf, 0)}) {
      s.clear();
      p.Intersect(Ray{o, bad}, 0, kInf, s);
      EXPECT_EQ(s.size(), 0);
    }
  }
}

}  // namespace
}  // namespace etalon::stress
