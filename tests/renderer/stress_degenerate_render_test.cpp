// Scene-level numerical robustness (docs/numerics.md): renders of near-degenerate quadrics — flat
// ellipsoids, thin cylinders, needle cones, a near-cylindrical frustum, a near-cone hyperboloid, a sphere
// typed with tiny noisy coefficients — seen close up: no NaN or inf, and every visible point on its
// primitive's boundary and on the surface of its definition.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "etalon/renderer/render.h"
#include "etalon/renderer/shapes.h"
#include "renderer/support/ld_math.h"
#include "renderer/support/random.h"
#include "renderer/support/stress_scene.h"

namespace etalon::stress {
namespace {

TEST(NearDegenerateRenders, FiniteAndOnTheSurface) {
  struct Part {
    const char* name;
    Primitive prim;
    Vec3 eye, look;  // a close-up, so that many pixels see the thin part
    double hfov;
    std::function<double(const Vec3&)> trueDistance = nullptr;  // from the definition, model frame
  };
  // Distance to an ellipsoid (first order, f/|∇f| of 1 − Σ(x/r)²), and to a capped cone's lateral
  // surface or caps, from their definitions (long double).
  auto ellipsoidDistance = [](const Vec3& c, const Vec3& r) {
    return [c, r](const Vec3& p) {
      LD f = 1, g2 = 0;
      for (int a = 0; a < 3; ++a) {
        const LD u = (static_cast<LD>(p[a]) - c[a]) / r[a];
        f -= u * u;
        g2 += 4 * u * u / (static_cast<LD>(r[a]) * r[a]);
      }
      return static_cast<double>(std::fabs(f) / std::sqrt(g2));
    };
  };
  auto coneDistance = [](const Vec3& b, double r0, const Vec3& t, double r1) {
    return [b, r0, t, r1](const Vec3& p) {
      const LD h = glm::length(t - b);
      const std::array<LD, 3> a{(t.x - b.x) / h, (t.y - b.y) / h, (t.z - b.z) / h};
      std::array<LD, 3> x{static_cast<LD>(p.x) - b.x, static_cast<LD>(p.y) - b.y, static_cast<LD>(p.z) - b.z};
      const LD s = x[0] * a[0] + x[1] * a[1] + x[2] * a[2];
      LD q2 = 0;
      for (int k = 0; k < 3; ++k)
        q2 += (x[static_cast<size_t>(k)] - s * a[static_cast<size_t>(k)]) *
              (x[static_cast<size_t>(k)] - s * a[static_cast<size_t>(k)]);
      const LD rad = r0 + (static_cast<LD>(r1) - r0) * s / h;
      const LD lateral = std::fabs(std::sqrt(q2) - rad) / std::sqrt(1 + (r1 - r0) * (r1 - r0) / (h * h));
      return static_cast<double>(std::min(lateral, std::min(std::fabs(s), std::fabs(s - h))));
    };
  };
  auto closeUp = [](const Vec3& p, const Vec3& axis, double dist) {  // a viewpoint beside an axis point
    const Vec3 w = glm::normalize(AnyPerpendicular(axis) + 0.3 * glm::normalize(axis));
    return p + dist * w;
  };
  std::vector<Part> parts;
  parts.push_back({"flat ellipsoid 1e-6 x 1 x 1 (standing)",
                   MakeEllipsoid({0, 0, 1}, {1e-6, 1, 1}),
                   {-2.2, -3.1, 2.4},
                   {0, 0, 0.5},
                   50,
                   ellipsoidDistance({0, 0, 1}, {1e-6, 1, 1})});
  parts.push_back({"flat ellipsoid rim, edge-on",
                   MakeEllipsoid({0, 0, 1}, {1e-6, 1, 1}),
                   {3e-6, 1.0 + 4e-6, 1.0},
                   {0, 1.0, 1.0},
                   90,
                   ellipsoidDistance({0, 0, 1}, {1e-6, 1, 1})});
  {
    const Vec3 b(-300, -200, 1), t(400, 500, 300);
    const Vec3 m = 0.5 * (b + t);
    parts.push_back({"cylinder r 1e-6 length 1e3", MakeCylinder(b, t, 1e-6), closeUp(m, t - b, 1e-4), m, 8,
                     coneDistance(b, 1e-6, t, 1e-6)});
    parts.push_back({"cylinder r 1e-6 length 1e3, end cap", MakeCylinder(b, t, 1e-6),
                     t + 3e-5 * glm::normalize(t - b) + Vec3(2e-6, 0, 0), t, 20, coneDistance(b, 1e-6, t, 1e-6)});
  }
  {
    const Vec3 b(0, 0, 0), t(0.2, 0.1, 1);
    const Vec3 m = 0.5 * (b + t);
    parts.push_back(
        {"cone half-angle 1e-9", MakeCone(b, 1e-9, t, 0), closeUp(m, t - b, 1e-8), m, 20, coneDistance(b, 1e-9, t, 0)});
    const Vec3 nearTip = t - 0.01 * (t - b);  // radius 1e-11
    parts.push_back({"cone half-angle 1e-9, near the apex", MakeCone(b, 1e-9, t, 0), closeUp(nearTip, t - b, 1e-10),
                     nearTip, 20, coneDistance(b, 1e-9, t, 0)});
    parts.push_back(
        {"needle cone 1e-3", MakeCone(b, 1e-3, t, 0), closeUp(m, t - b, 1e-2), m, 10, coneDistance(b, 1e-3, t, 0)});
  }
  parts.push_back({"frustum r 1 -> 1 - 1e-12",
                   MakeCone({0, 0, 0}, 1, {0, 0.2, 2}, 1 - 1e-12),
                   {-4, -6, 5},
                   {0, 0, 1},
                   50,
                   coneDistance({0, 0, 0}, 1, {0, 0.2, 2}, 1 - 1e-12)});
  parts.push_back({"hyperboloid waist 1e-6",
                   MakeQuadric({-1, -1, 1, 0, 0, 0, 0, 0, 0, 1e-12}, {{0, 0, 1, 1}, {0, 0, -1, 1}}),
                   {3e-5, -4e-5, 1e-5},
                   {0, 0, 0},
                   20});
  parts.push_back({"hyperboloid waist 1e-6, whole",
                   MakeQuadric({-1, -1, 1, 0, 0, 0, 0, 0, 0, 1e-12}, {{0, 0, 1, 1}, {0, 0, -1, 1}}),
                   {-2.2, -3.1, 2.4},
                   {0, 0, 0},
                   60});
  {
    std::array<double, 10> k = {-1e-12, -1e-12, -1e-12, 0, 0, 0, 0, 0, 0, 1e-12};
    std::mt19937_64 g(kSeed);
    for (double& c : k) c += 1e-22 * (static_cast<double>(g() % 2001) / 1000.0 - 1.0);
    parts.push_back({"1e-12 x sphere + noise", MakeQuadric(k, {}), {-2.2, -3.1, 2.4}, {0, 0, 0}, 50});
  }
  for (Part& part : parts) {
    SCOPED_TRACE(part.name);
    for (const double azimuth : {0.0, 33.0}) {
      Scene sc;
      const Affine place = PlacementTransform(Vec3(0.0), azimuth);
      CameraSpec cam;
      cam.position = place.Apply(part.eye);
      cam.lookAt = place.Apply(part.look);
      cam.width = cam.height = 128;
      cam.hfov_deg = part.hfov;
      sc.camera = Camera(cam);
      sc.lighting.sun = SunLight{SunDirection(kSunAzimuth, kSunElevation), Rgb(1.0)};
      sc.lighting.sky.radiance = Rgb(kSkyRatio / kPi);
      sc.ground = Ground{};
      sc.ground->height = -1;
      Material m;
      m.specular = 0.3;
      sc.AddObject(MakeModel({part.prim}, CsgOp::kUnion, m), Vec3(0.0), azimuth);
      sc.Finalize();
      const RenderOutput out = Render(sc);
      EXPECT_TRUE(cv::checkRange(out.radiance));
      EXPECT_TRUE(cv::checkRange(out.normal));
      const VisibleSurfaces vs = TraceVisible(sc, RenderWindow::Full(sc.camera));
      int onObject = 0, offSurface = 0, offTrue = 0;
      double worst = 0, worstTrue = 0;
      const Affine unplace{glm::transpose(place.L), Vec3(0.0)};  // the inverse rotation about z
      for (const SurfaceSample& smp : vs.samples) {
        EXPECT_FALSE(std::isnan(smp.depth));
        if (smp.id != 2) continue;
        ++onObject;
        EXPECT_TRUE(IsFinite(smp.p));
        // On the primitive's boundary to rounding: 32ε of the coordinates and of the distance travelled
        // (Classify measures the first-order distance f/|∇f|, or a plane's distance).
        const double tol = 32 * std::numeric_limits<double>::epsilon() *
                           (MaxAbsComponent(smp.p) + glm::length(smp.p - sc.camera.position()));
        const Primitive& pr = sc.primitives()[static_cast<size_t>(smp.prim)];
        if (pr.Classify(smp.p, tol) != 0) {
          ++offSurface;
          worst = std::max(worst, glm::length(smp.p - sc.camera.position()));
        }
        // And on the true (definition) surface, to the same tolerance: the kernels' frames keep thin
        // rotated parts exact (a baked rotation would move them by ε·aspect² of their size).
        if (part.trueDistance) {
          const double dist = part.trueDistance(unplace.Apply(smp.p));
          worstTrue = std::max(worstTrue, dist / tol);
          offTrue += !(dist <= tol);
        }
      }
      std::printf(
          "DEGENERATE RENDER %-40s az %2.0f: %5d object pixels, %d off the surface, %d off the true surface "
          "(worst %.2g of the tolerance)\n",
          part.name, azimuth, onObject, offSurface, offTrue, worstTrue);
      EXPECT_GT(onObject, 100);
      EXPECT_EQ(offSurface, 0);
      EXPECT_EQ(offTrue, 0);
    }
  }
}

}  // namespace
}  // namespace etalon::stress
