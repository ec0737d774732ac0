// Bicubic patches (§3.4.4): the basis changes against the book's forms, ray–patch Newton against points
// known to lie on the surface, seams, closed patch solids in CSG, transforms.
#include "etalon/renderer/patch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "etalon/core/error.h"
#include "etalon/renderer/csg.h"
#include "etalon/renderer/shapes.h"

namespace etalon {
namespace {

constexpr std::uint32_t kSeed = 0x7a7c4u;

PatchGrid RandomGrid(std::mt19937_64& rng, double bump) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PatchGrid g{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      g[static_cast<size_t>(i)][static_cast<size_t>(j)] =
          Vec3(i - 1.5 + 0.2 * u(rng), j - 1.5 + 0.2 * u(rng), bump * u(rng));
  return g;
}

// A periodic bicubic B-spline torus (closed in both directions): m × n control points.
std::vector<PatchGrid> TorusPatches(double R, double r, int m, int n, const Vec3& c) {
  std::vector<std::vector<Vec3>> grid(static_cast<size_t>(m), std::vector<Vec3>(static_cast<size_t>(n)));
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) {
      const double a = 2 * kPi * i / m, b = 2 * kPi * j / n;
      grid[static_cast<size_t>(i)][static_cast<size_t>(j)] =
          c + Vec3((R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a), r * std::sin(b));
    }
  return BSplineGridPatches(grid, true, true);
}

TEST(PatchBasis, ConversionsToBezierMatchTheBooksPolynomialForms) {
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (PatchForm form : {PatchForm::kBezier, PatchForm::kHermite, PatchForm::kBSpline}) {
    for (int k = 0; k < 50; ++k) {
      const PatchGrid g = RandomGrid(rng, 2.0);
      const PatchGrid b = ToBezier(form, g);
      for (int q = 0; q < 20; ++q) {
        const double s = u(rng), t = u(rng);
        const Vec3 a = EvalForm(form, g, s, t), e = EvalBezier(b, s, t).p;
        ASSERT_LT(glm::length(a - e), 1e-13 * 8) << "seed " << kSeed << " form " << int(form) << " patch " << k;
      }
    }
  }
  // Hermite: the geometry's corner values and derivatives are reproduced.
  const PatchGrid g = RandomGrid(rng, 2.0);
  const PatchGrid b = ToBezier(PatchForm::kHermite, g);
  const PatchPoint p00 = EvalBezier(b, 0, 0), p11 = EvalBezier(b, 1, 1);
  EXPECT_LT(glm::length(p00.p - g[0][0]), 1e-14);
  EXPECT_LT(glm::length(p11.p - g[1][1]), 1e-14);
  EXPECT_LT(glm::length(p00.ps - g[2][0]), 1e-13);  // ∂P/∂s at (0, 0)
  EXPECT_LT(glm::length(p00.pt - g[0][2]), 1e-13);  // ∂P/∂t at (0, 0)
}

TEST(PatchBasis, DerivativesMatchFiniteDifferencesAndSubPatchesCoincide) {
  std::mt19937_64 rng(kSeed + 1);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  for (int k = 0; k < 30; ++k) {
    const PatchGrid b = RandomGrid(rng, 1.5);
    const double s = u(rng), t = u(rng), h = 1e-6;
    const PatchPoint p = EvalBezier(b, s, t);
    const Vec3 fs = (EvalBezier(b, s + h, t).p - EvalBezier(b, s - h, t).p) / (2 * h);
    const Vec3 ft = (EvalBezier(b, s, t + h).p - EvalBezier(b, s, t - h).p) / (2 * h);
    EXPECT_LT(glm::length(fs - p.ps), 1e-7) << "seed " << kSeed + 1;
    EXPECT_LT(glm::length(ft - p.pt), 1e-7) << "seed " << kSeed + 1;
    // The sub-patch [0.25, 0.75] × [0.5, 1] at (0.5, 0.5) is the patch at (0.5, 0.75).
    const PatchGrid sub = SubPatch(b, 0.25, 0.75, 0.5, 1.0);
    EXPECT_LT(glm::length(EvalBezier(sub, 0.5, 0.5).p - EvalBezier(b, 0.5, 0.75).p), 1e-13);
  }
}

TEST(PatchIntersect, AFlatPatchIsItsPlane) {
  PatchGrid g{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      g[static_cast<size_t>(i)][static_cast<size_t>(j)] = Vec3(i / 3.0 * 2 - 1, j / 3.0 * 2 - 1, 0.5);
  const Primitive p = MakePatchSurface(PatchForm::kBezier, {g}, false);
  std::mt19937_64 rng(kSeed + 2);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  int hits = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 o(u(rng), u(rng), 3.0 + u(rng));
    const Vec3 target(u(rng), u(rng), 0.5);
    const Ray ray{o, target - o};
    SpanList spans;
    p.Intersect(ray, 0.0, kInf, spans);
    const bool inside = std::fabs(target.x) < 1 && std::fabs(target.y) < 1;
    const bool clear = std::fabs(std::fabs(target.x) - 1) > 1e-9 && std::fabs(std::fabs(target.y) - 1) > 1e-9;
    if (!clear) continue;
    ASSERT_EQ(spans.size(), inside ? 1 : 0) << "seed " << kSeed + 2 << " ray " << k;
    if (inside) {
      ++hits;
      EXPECT_NEAR(spans[0].in.t, 1.0, 1e-12);
      EXPECT_TRUE(spans[0].IsThin());
      EXPECT_LT(glm::length(p.OutwardNormal(spans[0].in.surf, ray.At(1.0)) - Vec3(0, 0, 1)), 1e-12);
    }
  }
  EXPECT_GT(hits, 5000);
}

// Rays through random points of random curved patches must find that point (its γ is 1 by construction),
// and every reported hit must lie on both the ray and the patch. Failures are counted, bounded, reported.
TEST(PatchIntersect, NewtonFindsKnownSurfacePointsOfRandomPatches) {
  std::mt19937_64 rng(kSeed + 3);
  std::uniform_real_distribution<double> u(0.0, 1.0), dir(-1.0, 1.0);
  const PatchStats before = ThreadPatchStats();
  std::int64_t rays = 0, missed = 0, bad = 0;
  for (int k = 0; k < 300; ++k) {
    const PatchGrid b = RandomGrid(rng, 1.2);
    const PatchSurface surf({b}, false);
    std::vector<PatchHit> hits;
    for (int q = 0; q < 400; ++q, ++rays) {
      const double s = 0.01 + 0.98 * u(rng), t = 0.01 + 0.98 * u(rng);
      const Vec3 target = EvalBezier(b, s, t).p;
      const Vec3 o = target + (2.0 + 8.0 * u(rng)) * glm::normalize(Vec3(dir(rng), dir(rng), dir(rng)));
      const Ray ray{o, target - o};
      surf.Hits(ray, 0.0, kInf, hits);
      bool found = false;
      for (const PatchHit& h : hits) {
        ASSERT_TRUE(std::isfinite(h.t) && std::isfinite(h.s) && std::isfinite(h.u));
        const double residual = glm::length(EvalBezier(b, h.s, h.u).p - ray.At(h.t));
        if (residual > 1e-9) ++bad;
        if (std::fabs(h.t - 1.0) * glm::length(ray.d) < 1e-8) found = true;
      }
      if (!found) ++missed;
    }
  }
  const PatchStats& after = ThreadPatchStats();
  std::cout << "[ patch ] " << rays << " rays: " << missed << " known points missed, " << bad
            << " hits off the surface; Newton starts " << after.seeds - before.seeds << ", converged "
            << after.converged - before.converged << ", failed " << after.failed - before.failed << "\n";
  EXPECT_EQ(bad, 0) << "seed " << kSeed + 3;
  EXPECT_LE(missed, rays / 10000) << "seed " << kSeed + 3;  // ≤ 1e-4: grazing views of folds
}

TEST(PatchIntersect, C2SeamsOfABSplineSurfaceHaveNoCracksAndNoDoubleHits) {
  // A 4 × 7 grid: 1 × 4 patches along t, joined C² across three seams (t = 0, 1 of neighbours).
  std::vector<std::vector<Vec3>> grid(4, std::vector<Vec3>(7));
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 7; ++j)
      grid[static_cast<size_t>(i)][static_cast<size_t>(j)] = Vec3(i, j, 0.6 * std::sin(1.3 * i + 0.9 * j));
  const std::vector<PatchGrid> patches = BSplineGridPatches(grid, false, false);
  ASSERT_EQ(patches.size(), 4u);
  std::vector<PatchGrid> bez;
  for (const PatchGrid& g : patches) bez.push_back(ToBezier(PatchForm::kBSpline, g));
  const PatchSurface surf(bez, false);
  std::mt19937_64 rng(kSeed + 4);
  std::uniform_real_distribution<double> u(0.0, 1.0), dir(-1.0, 1.0);
  std::vector<PatchHit> hits;
  int rays = 0;
  for (int seam = 0; seam < 3; ++seam)
    for (int k = 0; k < 2000; ++k, ++rays) {
      const double s = 0.02 + 0.96 * u(rng);
      const Vec3 target = EvalBezier(bez[static_cast<size_t>(seam)], s, 1.0).p;  // on the seam
      ASSERT_LT(glm::length(target - EvalBezier(bez[static_cast<size_t>(seam + 1)], s, 0.0).p), 1e-12);
      const Vec3 o = target + Vec3(dir(rng), dir(rng), 3.0 + u(rng));
      surf.Hits(Ray{o, target - o}, 0.0, 1.0 + 1e-6, hits);
      int atTarget = 0;
      for (const PatchHit& h : hits)
        if (std::fabs(h.t - 1.0) < 1e-8) ++atTarget;
      ASSERT_EQ(atTarget, 1) << "seed " << kSeed + 4 << " seam " << seam << " ray " << k;
    }
  EXPECT_EQ(rays, 6000);
}

TEST(PatchSolid, AClosedTorusClassifiesAndGivesAlternatingSpans) {
  const Primitive torus = MakePatchSurface(PatchForm::kBSpline, TorusPatches(2.0, 0.6, 12, 8, Vec3(0.0)), true);
  EXPECT_EQ(torus.patch->size(), 96);
  // The tube's centre circle is inside, the hole and far points are outside.
  for (int k = 0; k < 12; ++k) {
    const double a = 2 * kPi * (k + 0.3) / 12;
    EXPECT_EQ(torus.Classify(Vec3(2 * std::cos(a), 2 * std::sin(a), 0), 1e-9), 1) << k;
  }
  EXPECT_EQ(torus.Classify(Vec3(0, 0, 0), 1e-9), -1);
  EXPECT_EQ(torus.Classify(Vec3(5, 1, 0), 1e-9), -1);
  EXPECT_EQ(torus.Classify(Vec3(2, 0, 1.5), 1e-9), -1);
  // Along the x axis: two tube crossings on each side of the hole → two inside-spans.
  SpanList spans;
  torus.Intersect(Ray{Vec3(-6, 0.01, 0.02), Vec3(1, 0, 0)}, 0.0, kInf, spans);
  ASSERT_EQ(spans.size(), 2);
  EXPECT_LT(spans[0].in.t, spans[0].out.t);
  EXPECT_LT(spans[0].out.t, spans[1].in.t);
  // The outward normal on the outer equator points away from the axis.
  const Vec3 pIn = Vec3(-6, 0.01, 0.02) + spans[0].in.t * Vec3(1, 0, 0);
  EXPECT_LT(torus.OutwardNormal(spans[0].in.surf, pIn).x, -0.9);
  // Random lines: every span's midpoint is inside, every gap's midpoint outside.
  std::mt19937_64 rng(kSeed + 5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    const Vec3 o(u(rng), u(rng), 4.0), target(u(rng), u(rng), u(rng) * 0.25);
    const Ray ray{o, glm::normalize(target - o)};
    spans.clear();
    torus.Intersect(ray, 0.0, kInf, spans);
    for (int i = 0; i < spans.size(); ++i) {
      if (spans[i].out.t - spans[i].in.t < 1e-3) continue;
      EXPECT_EQ(torus.Classify(ray.At(0.5 * (spans[i].in.t + spans[i].out.t)), 1e-9), 1)
          << "seed " << kSeed + 5 << " ray " << k;
      ++checked;
      if (i + 1 < spans.size() && spans[i + 1].in.t - spans[i].out.t > 1e-3) {
        EXPECT_EQ(torus.Classify(ray.At(0.5 * (spans[i].out.t + spans[i + 1].in.t)), 1e-9), -1) << "ray " << k;
      }
    }
  }
  EXPECT_GT(checked, 50);
}

TEST(PatchSolid, CsgDifferenceCutsATorus) {
  // The torus minus a box through one side of the tube: a ray along the cut tube sees the box's face.
  std::vector<Primitive> prims;
  prims.push_back(MakePatchSurface(PatchForm::kBSpline, TorusPatches(2.0, 0.6, 12, 8, Vec3(0.0)), true));
  prims.push_back(MakeBox(Vec3(1.0, -1.0, -1.0), Vec3(3.5, 1.0, 1.0)));
  for (size_t i = 0; i < prims.size(); ++i) prims[i].index = static_cast<std::int32_t>(i);
  std::vector<CsgNode> nodes(3);
  nodes[0].op = CsgOp::kPrimitive;
  nodes[0].prim = 0;
  nodes[1].op = CsgOp::kPrimitive;
  nodes[1].prim = 1;
  nodes[2].op = CsgOp::kDifference;
  nodes[2].children = {0, 1};
  CsgTree tree(std::move(nodes), 2);
  tree.Finalize(prims);
  // From inside the cut (x = 2, y = 0, in the removed box) along +y: the solid resumes at the box face y = 1.
  const Ray ray{Vec3(2.0, 0.0, 0.05), Vec3(0, 1, 0)};
  const auto hit = tree.FirstHit(prims, ray, RayInv(ray), 0.0, kInf, 1e-9);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(ray.At(hit->t).y, 1.0, 1e-9);
  EXPECT_EQ(hit->prim, 1);
  EXPECT_EQ(tree.Classify(prims, Vec3(2.0, 0.0, 0.0), 1e-9), -1);
  EXPECT_EQ(tree.Classify(prims, Vec3(-2.0, 0.0, 0.0), 1e-9), 1);
}

TEST(PatchTransform, MovingControlPointsMovesHitsAndKeepsTheInsideSign) {
  const Primitive torus = MakePatchSurface(PatchForm::kBSpline, TorusPatches(2.0, 0.6, 10, 8, Vec3(0.0)), true);
  std::mt19937_64 rng(kSeed + 6);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int mirror = 0; mirror < 2; ++mirror) {
    Affine w{RotationAbout(glm::normalize(Vec3(1, 2, 3)), 0.7) * Mat3(mirror ? -1.3 : 1.3, 0, 0, 0, 0.8, 0, 0, 0, 1.1),
             Vec3(1e3, -2e3, 5)};
    Primitive moved = torus;
    moved.Transform(w);
    for (int k = 0; k < 200; ++k) {
      const Vec3 p(u(rng), u(rng), u(rng) * 0.5);
      EXPECT_EQ(moved.Classify(w.Apply(p), 1e-9), torus.Classify(p, 1e-9)) << "seed " << kSeed + 6 << " point " << k;
    }
    // A hit point maps to a hit point, and the outward normal stays outward.
    const Ray ray{Vec3(-6, 0.01, 0.02), Vec3(1, 0, 0)};
    SpanList a, b;
    torus.Intersect(ray, 0.0, kInf, a);
    const Ray mr{w.Apply(ray.o), w.L * ray.d};
    moved.Intersect(mr, 0.0, kInf, b);
    ASSERT_EQ(a.size(), b.size());
    for (int i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i].in.t, b[i].in.t, 1e-9);
    const Vec3 hit = mr.At(b[0].in.t);
    EXPECT_LT(glm::dot(moved.OutwardNormal(b[0].in.surf, hit), mr.d), 0.0) << "mirror " << mirror;
  }
}

TEST(PatchIntersect, GrazingAndDegenerateRaysGiveNoNaN) {
  SCOPED_TRACE(testing::Message() << "seed " << kSeed + 7);
  std::mt19937_64 rng(kSeed + 7);
  std::uniform_real_distribution<double> u(0.0, 1.0), dir(-1.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const PatchGrid b = RandomGrid(rng, 1.5);
    const PatchSurface surf({b}, false);
    std::vector<PatchHit> hits;
    for (int q = 0; q < 100; ++q) {
      // Along the tangent plane at a surface point, slightly lifted or not.
      const PatchPoint p = EvalBezier(b, u(rng), u(rng));
      const Vec3 tangent = glm::normalize(p.ps + dir(rng) * p.pt);
      const Vec3 n = glm::normalize(glm::cross(p.ps, p.pt));
      const Vec3 o = p.p - 5.0 * tangent + (q % 3) * 1e-12 * n;
      surf.Hits(Ray{o, tangent}, 0.0, kInf, hits);
      for (const PatchHit& h : hits) ASSERT_TRUE(std::isfinite(h.t) && std::isfinite(h.s) && std::isfinite(h.u));
    }
    surf.Hits(Ray{Vec3(0.0), Vec3(0.0)}, 0.0, kInf, hits);
    EXPECT_TRUE(hits.empty());
    surf.Hits(Ray{Vec3(std::nan(""), 0, 0), Vec3(0, 0, 1)}, 0.0, kInf, hits);
    EXPECT_TRUE(hits.empty());
  }
}

TEST(PatchSurfaceInput, DegeneratePatchesAreRejected) {
  PatchGrid g{};
  for (auto& row : g)
    for (Vec3& p : row) p = Vec3(1, 2, 3);
  EXPECT_THROW(MakePatchSurface(PatchForm::kBezier, {g}, false), InputError);
  EXPECT_THROW(MakePatchSurface(PatchForm::kBezier, {}, false), InputError);
  std::vector<std::vector<Vec3>> small(3, std::vector<Vec3>(5, Vec3(0.0)));
  EXPECT_THROW(BSplineGridPatches(small, false, false), InputError);
}

}  // namespace
}  // namespace etalon
