#include "etalon/renderer/camera.h"

#include <gtest/gtest.h>

#include <random>

namespace etalon {
namespace {

TEST(Camera, PrincipalRayGoesThroughImageCentre) {
  CameraSpec s;
  s.position = {1, 2, 3};
  s.lookAt = {4, -2, 0};
  s.width = 640;
  s.height = 480;
  Camera c(s);
  const Vec3 d = c.Direction(319.5, 239.5);
  EXPECT_NEAR(glm::length(d - glm::normalize(s.lookAt - s.position)), 0, 1e-12);
}

TEST(Camera, ProjectInvertsPrimaryRay) {
  const unsigned seed = 1234;
  SCOPED_TRACE(testing::Message() << "seed " << seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 1000; ++k) {
    CameraSpec s;
    s.position = {u(rng) * 10, u(rng) * 10, 5 + u(rng)};
    s.lookAt = {u(rng), u(rng), 0};
    s.width = 100 + static_cast<int>(50 * (u(rng) + 1));
    s.height = 80 + static_cast<int>(50 * (u(rng) + 1));
    s.hfov_deg = 40 + 30 * u(rng);
    Camera c(s);
    const double x = (u(rng) + 1) * 0.5 * (s.width - 1), y = (u(rng) + 1) * 0.5 * (s.height - 1);
    const Vec3 p = c.PrimaryRay(x, y).At(3.7);
    auto px = c.Project(p);
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(px->x, x, 1e-9);
    EXPECT_NEAR(px->y, y, 1e-9);
  }
}

TEST(Camera, ImageAxesPointRightAndDown) {
  CameraSpec s;
  s.position = {0, -10, 0};
  s.lookAt = {0, 0, 0};
  s.hfov_deg = 60;
  Camera c(s);
  // Looking north with Z up: east (+X) is to the right, up (+Z) is towards row 0.
  auto east = c.Project({1, 0, 0});
  auto up = c.Project({0, 0, 1});
  ASSERT_TRUE(east && up);
  EXPECT_GT(east->x, 319.5);
  EXPECT_LT(up->y, 239.5);
}

TEST(Camera, StraightDownUsesNorthAsUp) {
  CameraSpec s;
  s.position = {0, 0, 10};
  s.lookAt = {0, 0, 0};
  s.hfov_deg = 60;
  Camera c(s);
  auto north = c.Project({0, 1, 0});
  auto east = c.Project({1, 0, 0});
  ASSERT_TRUE(north && east);
  EXPECT_LT(north->y, 239.5);  // north is up in the image
  EXPECT_GT(east->x, 319.5);
}

TEST(Camera, HfovSpansTheFullWidth) {
  CameraSpec s;
  s.position = {0, 0, 0};
  s.lookAt = {0, 1, 0};
  s.width = 101;
  s.hfov_deg = 90;
  Camera c(s);
  // The left edge of pixel 0 (x = −0.5) is 45° off axis.
  const Vec3 d = c.Direction(-0.5, 0.5 * (s.height - 1));
  EXPECT_NEAR(Degrees(std::acos(glm::dot(d, Vec3(0, 1, 0)))), 45.0, 1e-9);
}

TEST(AutoFrame, BoundingSphereFillsTheRequestedFraction) {
  CameraSpec s;
  s.position = {0, -20, 5};
  s.width = 400;
  s.height = 300;
  Bounds3 b{{-1, -1, 0}, {1, 1, 2}};
  CameraSpec f = AutoFrame(s, b, 0.8);
  Camera c(f);
  // The sphere of diameter |diag| at the box centre spans ≈ 0.8·(300 − 1) pixels vertically.
  const double range = glm::length(b.Center() - s.position);
  const double r = 0.5 * glm::length(b.Diagonal());
  const double spanPx = 2 * r / range * c.focal_px();
  EXPECT_NEAR(spanPx, 0.8 * 299, 0.5);
}

TEST(AutoFrame, NyquistHalvesTheForeshortenedDetail) {
  EXPECT_DOUBLE_EQ(NyquistSampleDistance(0.1, 0), 0.05);
  EXPECT_NEAR(NyquistSampleDistance(0.1, 60), 0.025, 1e-15);
}

// --- the other image geometries (§1.5) ----------------------------------------------------------------------

CameraSpec OtherSpec(CameraModel m) {
  CameraSpec s;
  s.model = m;
  s.position = {3, -8, 5};
  s.lookAt = {0, 0, 0.5};
  s.width = 320;
  s.height = 200;
  s.hfov_deg = m == CameraModel::kPanoramic ? 270.0 : 50.0;
  if (m == CameraModel::kOrthographic) s.viewWidth_m = 6.0, s.hfov_deg.reset();
  if (m == CameraModel::kPushbroom) s.lineSpacing_m = 0.05;
  return s;
}

TEST(OtherCameras, ProjectInvertsPrimaryRayForEveryModel) {
  const std::uint32_t seed = 0xca3e7;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0, 319), uy(0, 199), ut(0.5, 30);
  for (CameraModel m : {CameraModel::kOrthographic, CameraModel::kPushbroom, CameraModel::kPanoramic}) {
    const Camera c(OtherSpec(m));
    for (int k = 0; k < 2000; ++k) {
      const double x = ux(rng), y = uy(rng);
      const Ray r = c.PrimaryRay(x, y);
      EXPECT_NEAR(glm::length(r.d), 1.0, 1e-14);
      const auto px = c.Project(r.At(ut(rng)));
      ASSERT_TRUE(px.has_value()) << "seed " << seed << " model " << int(m);
      EXPECT_NEAR(px->x, x, 1e-8) << "seed " << seed << " model " << int(m);
      EXPECT_NEAR(px->y, y, 1e-8) << "seed " << seed << " model " << int(m);
      // The view vector at a point points back along the ray that sees it.
      EXPECT_NEAR(glm::dot(c.ViewVector(r.At(3.0)), -r.d), 1.0, 1e-12);
    }
  }
}

TEST(OtherCameras, OrthographicRaysAreParallelAndEquallySpaced) {
  const Camera c(OtherSpec(CameraModel::kOrthographic));
  const Ray a = c.PrimaryRay(10, 20), b = c.PrimaryRay(11, 20), d = c.PrimaryRay(10, 21);
  EXPECT_NEAR(glm::length(a.d - b.d), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(b.o - a.o), 6.0 / 320, 1e-14);
  EXPECT_NEAR(glm::length(d.o - a.o), 6.0 / 320, 1e-14);
  EXPECT_NEAR(glm::dot(b.o - a.o, a.d), 0.0, 1e-15);
}

TEST(OtherCameras, IsometricViewShowsTheAxesAt120DegreesWithEqualScale) {
  // The scene parser turns "isometric" into an orthographic view along the cube diagonal (§1.5.1).
  CameraSpec s = OtherSpec(CameraModel::kOrthographic);
  const Vec3 v = s.position - s.lookAt;
  s.position = s.lookAt + glm::length(v) * glm::normalize(Vec3(1, -1, 1));
  const Camera c(s);
  const Vec2 o = *c.Project(s.lookAt);
  const Vec2 ex = *c.Project(s.lookAt + Vec3(1, 0, 0)) - o,
             ey = *c.Project(s.lookAt + Vec3(0, -1, 0)) - o,  // the octant's axes: +X, −Y, +Z

      ez = *c.Project(s.lookAt + Vec3(0, 0, 1)) - o;
  EXPECT_NEAR(glm::length(ex), glm::length(ey), 1e-9);
  EXPECT_NEAR(glm::length(ey), glm::length(ez), 1e-9);
  auto angle = [](const Vec2& a, const Vec2& b) {
    return Degrees(std::acos(glm::dot(a, b) / (glm::length(a) * glm::length(b))));
  };
  EXPECT_NEAR(angle(ex, ey), 120.0, 1e-9);
  EXPECT_NEAR(angle(ey, ez), 120.0, 1e-9);
  EXPECT_NEAR(angle(ez, ex), 120.0, 1e-9);
  EXPECT_NEAR(ez.x, 0.0, 1e-9);  // Z stays vertical on the image
}

TEST(OtherCameras, PushbroomRowsComeFromSuccessivePlatformPositions) {
  const Camera c(OtherSpec(CameraModel::kPushbroom));
  const Ray r0 = c.PrimaryRay(100, 50), r1 = c.PrimaryRay(100, 51), r2 = c.PrimaryRay(200, 51);
  EXPECT_NEAR(glm::length(r1.o - r0.o), 0.05, 1e-14);  // one line spacing per row
  EXPECT_NEAR(glm::length(r1.d - r0.d), 0.0, 1e-14);   // the same look within the line
  EXPECT_NEAR(glm::length(r2.o - r1.o), 0.0, 1e-15);   // one position per row
  EXPECT_NEAR(glm::dot(r2.d, c.up()), 0.0, 1e-15);     // each row scans the plane ⊥ the flight direction
}

TEST(OtherCameras, PanoramicColumnsAreLinearInAzimuth) {
  const Camera c(OtherSpec(CameraModel::kPanoramic));
  // 270° over 320 columns: the column 80 px right of the centre looks 67.5° right of forward, horizontally.
  const double cx = 159.5, cy = 99.5;
  const Vec3 d = c.Direction(cx + 80, cy);
  const Vec3 h = glm::normalize(d - glm::dot(d, c.up()) * c.up());
  EXPECT_NEAR(Degrees(std::atan2(glm::dot(h, c.right()), glm::dot(h, c.forward()))), 67.5, 1e-9);
  EXPECT_NEAR(glm::dot(d, c.up()), 0.0, 1e-14);
  const Vec3 edge = c.Direction(-0.5, cy);  // the left edge of the image: half the sweep
  EXPECT_NEAR(Degrees(std::atan2(glm::dot(edge, c.right()), glm::dot(edge, c.forward()))), -135.0, 1e-9);
}

}  // namespace
}  // namespace etalon
