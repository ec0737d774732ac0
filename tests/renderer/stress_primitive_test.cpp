// Numerical-robustness acceptance of the primitive kernels (docs/numerics.md), 1: seeded stress. For every
// primitive kind, 10⁶ random rays (1000 random primitives × 1000 rays, each primitive randomly rotated,
// scaled — anisotropically and mirrored for some — and translated through Primitive::Transform) are
// intersected by etalon (double) and by an independent long-double reference that solves the primitive's
// *definition* (box corners, centre/radii, base/top/radii, the user's quadric coefficients, polygon
// vertices) in its model frame, with the ray mapped back through the inverse transform in long double.
// Measured: the relative error of every span end |Δt|·|d| / (|t|·|d| + s) (s: the primitive's size), the
// normal angle error, and the topological disagreements (span count, entry/exit surfaces, inside/outside
// origin). A disagreement is allowed only when the reference itself produces etalon's answer for a ray
// displaced by at most δ perpendicular to itself, i.e. when the ray passes within δ of an edge, vertex,
// apex or tangent point. The generators, the reference and the comparison are tests/renderer/support/.
// Special rays: special_rays_test.cpp; near-degenerate quadrics: stress_near_degenerate_test.cpp.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "etalon/renderer/primitive.h"
#include "renderer/support/ray_comparison.h"

namespace etalon::stress {
namespace {

class PrimitiveStress : public testing::TestWithParam<Kind> {};

TEST_P(PrimitiveStress, MillionRandomRaysAgainstLongDoubleReference) {
  const Kind kind = GetParam();
  SCOPED_TRACE(
      fmt::format("seed {:#x}, kind '{}' (per-primitive seeds are printed with each failure)", kSeed, KindName(kind)));
  const Bounds bnd;
  const auto t0 = std::chrono::steady_clock::now();
  Stats st = RunKind(kind, 1000, 1000, bnd);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "STRESS %-21s rays %lld hits %lld ends %lld | t rel err max %.2e p99.9 %.2e | wc max %.2e | "
      "cond max %.0f eps | normal max %.2e p99.9 %.2e wc max %.2e cond max %.0f eps | disagree count %lld surf %lld "
      "(random %lld) max delta %.2e unexplained %lld | %.2fs\n",
      KindName(kind), static_cast<long long>(st.rays), static_cast<long long>(st.hits), static_cast<long long>(st.ends),
      Max(st.errT), Quantile(st.errT, 0.999), Max(st.errTwc), Max(st.errTcond), Max(st.errN), Quantile(st.errN, 0.999),
      Max(st.errNwc), Max(st.errNcond), static_cast<long long>(st.disagreeCount),
      static_cast<long long>(st.disagreeSurf), static_cast<long long>(st.disagreeRandom), st.maxDelta,
      static_cast<long long>(st.unexplained), secs);
  std::printf(
      "TABLE | %s | %.2e | %.2e | %.2e | %.2e | %.1f | %.2e | %.2e | %.2e | %.1f | %lld | %lld | %lld | %.1e |\n",
      KindName(kind), Max(st.errT), Quantile(st.errT, 0.999), Max(st.errTwc), Quantile(st.errTwc, 0.999),
      Max(st.errTcond), Max(st.errN), Quantile(st.errN, 0.999), Max(st.errNwc), Max(st.errNcond),
      static_cast<long long>(st.disagreeCount), static_cast<long long>(st.disagreeSurf),
      static_cast<long long>(st.disagreeRandom), st.maxDelta);
  std::printf(
      "  %lld ends beyond the 1/|cos θ| model: error ≤ %.3g × the reference's own sensitivity, %lld near an event\n",
      static_cast<long long>(st.sensitivityChecked), st.maxSensRatio, static_cast<long long>(st.nearEventEnds));
  std::printf("  worst t (cond-normalised %.3g): %s\n  worst normal (cond-normalised %.3g): %s\n", st.worstTcond,
              st.worstTcondAt.c_str(), st.worstNcond, st.worstNcondAt.c_str());
  for (const std::string& f : st.failures) ADD_FAILURE() << f;
  EXPECT_EQ(st.rays, 1000000);
  EXPECT_GT(st.hits, st.rays / 4);
  EXPECT_EQ(st.nonFinite, 0);
  EXPECT_EQ(st.outOfBounds, 0);
  EXPECT_EQ(st.unexplained, 0);
  EXPECT_LE(Max(st.errTwc), bnd.errTwc);
  EXPECT_LE(st.maxSensRatio, bnd.sensitivity);
  EXPECT_LE(Max(st.errNwc), bnd.errNwc);
  EXPECT_LE(Max(st.errNcond), bnd.errNcond);
  EXPECT_LE(st.maxDelta, bnd.delta);
  EXPECT_LE(static_cast<double>(st.disagreeRandom), bnd.randomRate * static_cast<double>(st.rays));
}

INSTANTIATE_TEST_SUITE_P(AllKinds, PrimitiveStress,
                         testing::Values(Kind::kBox, Kind::kPolyhedron, Kind::kSphere, Kind::kEllipsoid,
                                         Kind::kCylinder, Kind::kConeFrustum, Kind::kConeApex, Kind::kDoubleCone,
                                         Kind::kHyperboloid1, Kind::kHyperboloid2, Kind::kParaboloid, Kind::kPolygon),
                         [](const testing::TestParamInfo<Kind>& p) {
                           std::string n = KindName(p.param);
                           for (char& ch : n)
                             if (ch == ' ') ch = '_';
                           return n;
                         });

// STRESS_DEBUG="kind prim ray" prints both answers for one ray (kind 100 + i: near-degenerate case i) and
// checks it as the stress does; skipped without it.
TEST(PrimitiveStressDebug, OneRay) {
  const char* env = std::getenv("STRESS_DEBUG");
  if (!env) GTEST_SKIP();
  int kind = 0, i = 0, ray = 0;
  std::sscanf(env, "%d %d %d", &kind, &i, &ray);  // kind ≥ 100: near-degenerate case kind − 100
  const std::uint64_t seed = kind >= 100 ? DegenerateSeed(kind - 100, i) : KindSeed(static_cast<Kind>(kind), i);
  Rng rng(seed);
  Case cs;
  if (kind >= 100)
    MakeDegenerate(kind - 100, cs, rng);
  else
    cs = MakeCase(static_cast<Kind>(kind), rng);
  Place(cs, rng);
  Ray r{};
  int type = 0;
  for (int k = 0; k <= ray; ++k) r = DrawRay(cs, rng, type);
  SpanList es;
  cs.prim.Intersect(r, 0.0, kInf, es);
  const L3 ol = Mul(cs.Linv, ToL(r.o) - cs.T), dl = Mul(cs.Linv, ToL(r.d));
  const auto rs = cs.ref.Spans(ol, dl);
  std::printf("type %d s %.3g |T| %.3g\n", type, cs.s, cs.tMag);
  for (const Span& x : es)
    std::printf("etalon: [%.17g (%d,%d), %.17g (%d,%d)]\n", x.in.t, x.in.prim, x.in.surf, x.out.t, x.out.prim,
                x.out.surf);
  for (const RSpan& x : rs) std::printf("ref:    [%.20Lg (%d), %.20Lg (%d)]\n", x.in.t, x.in.surf, x.out.t, x.out.surf);
  if (cs.prim.kind == PrimitiveKind::kQuadric) {
    const Quadric& q = cs.prim.quadric;
    const Vec3 x0 = q.Local(r.o), dl2 = q.frame * r.d;
    const double tc = -glm::dot(x0, dl2) / glm::dot(dl2, dl2);
    const Vec3 xc = x0 + tc * dl2;
    const Vec3 Axb = q.A * xc + q.b;
    const double a = glm::dot(dl2, q.A * dl2), b = glm::dot(dl2, Axb), c = glm::dot(xc, Axb) + glm::dot(q.b, xc) + q.c;
    std::printf("etalon quadric: x0 %.6g %.6g %.6g  tc %.17g xc %.6g %.6g %.6g  a %.6g b %.6g c %.6g disc %.6g\n", x0.x,
                x0.y, x0.z, tc, xc.x, xc.y, xc.z, a, b, c, b * b - a * c);
    const double tv = -b / a;
    const double size = cs.prim.bounds.IsBounded() ? MaxAbsComponent(cs.prim.bounds.Diagonal()) : 0.0;
    std::printf("vertex step: |tv| |d| %.6g reach %.6g (origin %.6g size %.6g)\n", std::fabs(tv) * MaxAbsComponent(r.d),
                MaxAbsComponent(r.o - q.origin) + size, MaxAbsComponent(r.o - q.origin), size);
    const L3 xr = ol + (Dot(cs.ref.anchor - ol, dl) / Dot(dl, dl)) * dl;
    LD qa, qb, qc;
    cs.ref.Along(xr, dl, qa, qb, qc);
    std::printf("ref: xc-anchor %.6Lg %.6Lg %.6Lg a %.6Lg b %.6Lg c %.6Lg disc %.6Lg\n", (xr - cs.ref.anchor).x,
                (xr - cs.ref.anchor).y, (xr - cs.ref.anchor).z, qa, qb, qc, qb * qb - qa * qc);
  }
  std::printf("local ray o %.10Lg %.10Lg %.10Lg d %.10Lg %.10Lg %.10Lg\n", ol.x, ol.y, ol.z, dl.x, dl.y, dl.z);
  if (cs.ref.polygon) {
    const LD t = -ol.z / dl.z;
    std::printf("ref crossing t %.17Lg at %.17Lg %.17Lg\n", t, ol.x + t * dl.x, ol.y + t * dl.y);
  }
  for (const L3& v : cs.ref.poly) std::printf("vertex %.17Lg %.17Lg %.17Lg\n", v.x, v.y, v.z);
  if (!es.empty()) {
    const Vec3 hp = r.At(es[0].in.t);
    const L3 hl = Mul(cs.Linv, ToL(hp) - cs.T);
    std::printf("etalon hit local %.17Lg %.17Lg %.17Lg support %.3g\n", hl.x, hl.y, hl.z, cs.prim.support.Eval(hp));
    for (const Plane& e : cs.prim.planes) std::printf("  edge plane %.6g\n", e.Eval(hp));
  }
  for (size_t k = 0; k < cs.ref.planes.size(); ++k) {
    const auto& pl = cs.ref.planes[k];
    std::printf("plane %zu: ref num %.6Lg den %.6Lg t %.20Lg | etalon num %.6g den %.6g\n", k,
                Dot(pl.first, ol) + pl.second, Dot(pl.first, dl), -(Dot(pl.first, ol) + pl.second) / Dot(pl.first, dl),
                cs.prim.planes[k].Eval(r.o), glm::dot(cs.prim.planes[k].n, r.d));
  }
  // The ray through the stress comparison: its failures (if any) fail this case.
  Stats st;
  CompareRay(
      cs, r, type, st, [&] { return fmt::format("[STRESS_DEBUG '{}' seed {:#x} type {}]", env, seed, type); },
      Bounds{});
  for (const std::string& f : st.failures) ADD_FAILURE() << f;
  EXPECT_EQ(st.rays, 1);
}

}  // namespace
}  // namespace etalon::stress
