// Scene-level numerical robustness (docs/numerics.md): a seeded sweep of 60 random scenes — random CSG
// models of every primitive kind at 10⁻³ … 10³ m scales and up to 10⁵ m from the origin, cameras possibly
// inside objects, every light kind — where radiance and normals must be finite everywhere and depth finite
// or +inf, also for degenerate rays. The random models: tests/renderer/support/random_scene.h.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>

#include "etalon/renderer/render.h"
#include "renderer/support/random.h"
#include "renderer/support/random_scene.h"
#include "renderer/support/stress_scene.h"

namespace etalon::stress {
namespace {

TEST(NanInfSweep, RandomScenes) {
  for (int sceneIndex = 0; sceneIndex < 60; ++sceneIndex) {
    const std::uint64_t seed = kSeed + 7919ULL * static_cast<std::uint64_t>(sceneIndex);
    SCOPED_TRACE(fmt::format("scene {} (seed {})", sceneIndex, seed));
    SceneRng r(seed);
    Scene sc;
    const double scale = std::pow(10.0, r.U(-3, 3));
    const Vec3 offset = r.U() < 0.3 ? r.Unit() * std::pow(10.0, r.U(0, 5)) : Vec3(0.0);
    CameraSpec cam;
    const int camKind = r.I(5);
    cam.position = offset + scale * (camKind == 0 ? r.V(1.5) + Vec3(0, 0, 1.5)  // possibly inside an object
                                                  : r.Unit() * r.U(3, 30) + Vec3(0, 0, 2));
    cam.lookAt = offset + scale * (camKind == 1 ? Vec3(cam.position - offset) / scale - Vec3(0, 0, 5)  // straight down
                                                : r.V(1) + Vec3(0, 0, 1));
    cam.width = 64;
    cam.height = 48;
    cam.hfov_deg = r.U(5, 120);
    sc.camera = Camera(cam);
    if (r.U() < 0.85) {
      Vec3 u = r.Unit();
      if (r.U() < 0.1) u = Vec3(0, 0, 1);  // the sun at the zenith
      sc.lighting.sun = SunLight{u, Rgb(r.U(0.1, 2))};
    }
    if (r.U() < 0.7) sc.lighting.sky.radiance = Rgb(r.U(0, 0.3));
    const int nLights = r.I(3);
    for (int k = 0; k < nLights; ++k) {
      PointLight pl;
      pl.position = offset + scale * (r.V(3) + Vec3(0, 0, 2));
      pl.intensity = Rgb(r.U(0, 10));
      pl.axis = r.Unit();
      pl.exponent = r.U() < 0.5 ? 0 : r.U(0.5, 20);
      sc.lighting.points.push_back(pl);
    }
    if (r.U() < 0.8) {
      Ground g;
      g.height = offset.z + scale * r.U(-1, 0.5);
      sc.ground = g;
    } else {
      sc.ground.reset();
    }
    sc.settings.shadows = r.U() < 0.8;
    sc.settings.samplesPerPixel = r.U() < 0.3 ? 4 : 1;
    const int nObjects = 1 + r.I(4);
    for (int k = 0; k < nObjects; ++k) {
      Model m = RandomModel(r);
      // Scale the model about its origin, then place it.
      for (Primitive& p : m.primitives) p.Transform(Affine{Mat3(scale), Vec3(0.0)});
      FinalizeBounds(m);
      sc.AddObject(m, offset + scale * Vec3(r.U(-2, 2), r.U(-2, 2), 0), r.U(0, 360));
    }
    sc.Finalize();
    const RenderOutput out = Render(sc);
    ASSERT_TRUE(cv::checkRange(out.radiance)) << "NaN/inf radiance";
    ASSERT_TRUE(cv::checkRange(out.normal)) << "NaN/inf normal";
    for (int i = 0; i < out.depth.rows; ++i)
      for (int j = 0; j < out.depth.cols; ++j) {
        const float dpt = out.depth.at<float>(i, j);
        ASSERT_TRUE(std::isfinite(dpt) || dpt == std::numeric_limits<float>::infinity()) << "depth " << dpt;
        ASSERT_GE(dpt, 0.0f);
      }
    // TraceRay with degenerate rays must not produce NaN either.
    for (const Vec3 d : {Vec3(0.0), Vec3(1e-310, 0, 0), Vec3(0, 0, -1e-300), Vec3(1e300, 1e300, -1e300)}) {
      const SurfaceSample smp = TraceRay(sc, Ray{sc.camera.position(), d});
      EXPECT_FALSE(std::isnan(smp.depth));
      EXPECT_TRUE(std::isfinite(smp.n.x) && std::isfinite(smp.n.y) && std::isfinite(smp.n.z));
    }
  }
}

}  // namespace
}  // namespace etalon::stress
