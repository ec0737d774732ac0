#include "etalon/renderer/camera.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>
#include <vector>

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

// --- lens distortion (camera.distortion) -------------------------------------------------------------------

// A strong barrel with every term, on a 60° view (the test photos' lens).
CameraSpec DistortedSpec() {
  CameraSpec s;
  s.position = {0.3, -1.2, 0.9};
  s.lookAt = {0.05, 0.1, 0};
  s.width = 320;
  s.height = 240;
  s.hfov_deg = 60;
  s.distortion = LensDistortion{-0.2, 0.03, 0.0012, -0.0015, -0.004};
  return s;
}

// World points in front of the camera whose ideal image lies within ±`reach` of the pinhole image's half-size.
std::vector<Vec3> PointsInView(const Camera& c, unsigned seed, int n, double reach = 1.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-reach, reach), depth(0.3, 20);
  std::vector<Vec3> pts;
  for (int k = 0; k < n; ++k) {
    const double x = u(rng) * 0.5 * c.width() / c.focal_px(), y = u(rng) * 0.5 * c.height() / c.focal_px();
    pts.push_back(c.position() + depth(rng) * (c.forward() + x * c.right() - y * c.up()));
  }
  return pts;
}

TEST(DistortedCamera, ProjectAgreesWithOpenCvProjectPoints) {
  const unsigned seed = 4242;
  const Camera c(DistortedSpec());
  const std::vector<Vec3> pts = PointsInView(c, seed, 2000);
  // OpenCV's camera frame: x right, y down (−up), z forward; X_c = R (X_w − C).
  const cv::Matx33d R(c.right().x, c.right().y, c.right().z, -c.up().x, -c.up().y, -c.up().z, c.forward().x,
                      c.forward().y, c.forward().z);
  cv::Vec3d rvec;
  cv::Rodrigues(R, rvec);
  const cv::Vec3d C(c.position().x, c.position().y, c.position().z);
  const cv::Vec3d tvec = -(R * C);
  const cv::Matx33d K(c.focal_px(), 0, 0.5 * (c.width() - 1), 0, c.focal_px(), 0.5 * (c.height() - 1), 0, 0, 1);
  const LensDistortion d = *DistortedSpec().distortion;
  std::vector<cv::Point3d> world;
  for (const Vec3& p : pts) world.emplace_back(p.x, p.y, p.z);
  std::vector<cv::Point2d> px;
  cv::projectPoints(world, rvec, tvec, K, std::vector<double>{d.k1, d.k2, d.p1, d.p2, d.k3}, px);
  for (size_t k = 0; k < pts.size(); ++k) {
    const auto q = c.Project(pts[k]);
    ASSERT_TRUE(q.has_value()) << "seed " << seed << " point " << k;
    EXPECT_NEAR(q->x, px[k].x, 1e-9) << "seed " << seed << " point " << k;
    EXPECT_NEAR(q->y, px[k].y, 1e-9) << "seed " << seed << " point " << k;
  }
}

TEST(DistortedCamera, TheRayThroughAPointsProjectionPointsAtIt) {
  const unsigned seed = 99;
  const Camera c(DistortedSpec());
  double worst = 0;
  for (const Vec3& p : PointsInView(c, seed, 5000, 1.05)) {
    const auto q = c.Project(p);
    ASSERT_TRUE(q.has_value()) << "seed " << seed;
    const Vec3 d = c.Direction(q->x, q->y), v = glm::normalize(p - c.position());
    worst = std::max(worst, std::atan2(glm::length(glm::cross(d, v)), glm::dot(d, v)));
    EXPECT_EQ(c.PrimaryRay(q->x, q->y).o, c.position());
  }
  EXPECT_LE(worst, 1e-9) << "seed " << seed;
  // And the other way: the projection of a point on a pixel's ray is that pixel.
  for (double y = -0.5; y <= 239.5; y += 7.25)
    for (double x = -0.5; x <= 319.5; x += 9.5) {
      const auto q = c.Project(c.PrimaryRay(x, y).At(2.5));
      ASSERT_TRUE(q.has_value());
      EXPECT_NEAR(q->x, x, 1e-9);
      EXPECT_NEAR(q->y, y, 1e-9);
    }
}

TEST(DistortedCamera, BarrelDistortionPullsTheImageTowardsTheCentre) {
  CameraSpec s = DistortedSpec();
  const Camera bent(s);
  s.distortion.reset();
  const Camera straight(s);
  EXPECT_FALSE(straight.Distorted());
  EXPECT_TRUE(bent.Distorted());
  // The principal ray is unchanged; a point seen near the corner by the pinhole lies nearer the centre.
  const Vec2 centre(159.5, 119.5);
  EXPECT_NEAR(glm::length(*bent.Project(s.lookAt) - centre), 0, 1e-9);
  const Vec3 p = straight.PrimaryRay(10, 10).At(1.0);
  const Vec2 q = *bent.Project(p);
  EXPECT_LT(glm::length(q - centre), glm::length(Vec2(10, 10) - centre) - 10);
}

TEST(DistortedCamera, ZeroCoefficientsAreTheUndistortedCamera) {
  CameraSpec s = DistortedSpec();
  s.distortion = LensDistortion{};
  const Camera zero(s);
  s.distortion.reset();
  const Camera none(s);
  EXPECT_FALSE(zero.Distorted());
  for (double y : {0.0, 17.25, 239.0})
    for (double x : {0.0, 101.5, 319.0}) {
      EXPECT_EQ(zero.PrimaryRay(x, y).d, none.PrimaryRay(x, y).d);
      EXPECT_EQ(*zero.Project(zero.PrimaryRay(x, y).At(3)), *none.Project(none.PrimaryRay(x, y).At(3)));
    }
}

// Resized keeps the focal length and the lens about the new centre: a point's image moves with the centre.
TEST(DistortedCamera, ResizedKeepsTheLensAboutTheNewCentre) {
  const Camera c(DistortedSpec());
  const Camera r = c.Resized(400, 300);
  EXPECT_TRUE(r.Distorted());
  EXPECT_EQ(r.focal_px(), c.focal_px());
  const Vec2 shift(0.5 * (400 - 320), 0.5 * (300 - 240));
  for (const Vec3& p : PointsInView(c, 5, 200)) {
    const Vec2 a = *c.Project(p), b = *r.Project(p);
    EXPECT_NEAR(b.x - a.x, shift.x, 1e-9);
    EXPECT_NEAR(b.y - a.y, shift.y, 1e-9);
  }
}

// A point far outside the image's ideal extent, where the lens polynomial would fold it back into the
// image (r = 3 with k1 = −0.2 gives r' = 3 (1 − 1.8) < 0), does not project.
TEST(DistortedCamera, PointsOutsideTheLensExtentDoNotProject) {
  CameraSpec s = DistortedSpec();
  s.distortion = LensDistortion{-0.2, 0, 0, 0, 0};
  const Camera c(s);
  EXPECT_FALSE(c.Project(c.position() + c.forward() + 3.0 * c.right()).has_value());
  EXPECT_TRUE(c.Project(c.position() + c.forward() + 0.5 * c.right()).has_value());
}

// The bound used by the screen shells and the reference footprints: every point of a box (its faces,
// densely sampled) that projects lies inside the box's HullImageBounds, for random boxes near and across
// the image's edge; a box that no pixel sees gets an empty bound.
TEST(DistortedCamera, HullImageBoundsHoldTheImageOfTheWholeBox) {
  const unsigned seed = 31337;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), size(0.02, 0.6);
  const Camera c(DistortedSpec());
  for (int k = 0; k < 300; ++k) {
    const Vec3 centre = PointsInView(c, seed + static_cast<unsigned>(k), 1, 1.4)[0];
    const Vec3 half(size(rng), size(rng), size(rng));
    const Bounds3 b{centre - half, centre + half};
    Vec3 corners[8];
    for (int i = 0; i < 8; ++i) corners[i] = b.Corner(i);
    const std::optional<PixelBounds> bounds = c.HullImageBounds(corners);
    if (!bounds) continue;  // reaches behind the camera
    const int n = 40;
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side)
        for (int i = 0; i <= n; ++i)
          for (int j = 0; j <= n; ++j) {
            Vec3 t;
            t[axis] = side;
            t[(axis + 1) % 3] = double(i) / n;
            t[(axis + 2) % 3] = double(j) / n;
            const auto q = c.Project(b.lo + t * (b.hi - b.lo));
            if (!q) continue;
            ASSERT_FALSE(bounds->IsEmpty()) << "seed " << seed << " box " << k;
            ASSERT_GE(q->x, bounds->lo.x) << "seed " << seed << " box " << k;
            ASSERT_LE(q->x, bounds->hi.x) << "seed " << seed << " box " << k;
            ASSERT_GE(q->y, bounds->lo.y) << "seed " << seed << " box " << k;
            ASSERT_LE(q->y, bounds->hi.y) << "seed " << seed << " box " << k;
          }
  }
  // Without distortion the bound is the box of the corners' images, as before.
  CameraSpec s = DistortedSpec();
  s.distortion.reset();
  const Camera straight(s);
  const Bounds3 b{{-0.1, -0.1, 0}, {0.1, 0.2, 0.3}};
  Vec3 corners[8];
  PixelBounds expect;
  for (int i = 0; i < 8; ++i) {
    corners[i] = b.Corner(i);
    expect.lo = glm::min(expect.lo, *straight.Project(corners[i]));
    expect.hi = glm::max(expect.hi, *straight.Project(corners[i]));
  }
  const std::optional<PixelBounds> got = straight.HullImageBounds(corners);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->lo, expect.lo);
  EXPECT_EQ(got->hi, expect.hi);
  // A box beside the camera's view, out of reach of every ray: empty.
  const Vec3 aside = c.position() + c.forward() + 3.0 * c.right();
  const Bounds3 out{aside - Vec3(0.05), aside + Vec3(0.05)};
  for (int i = 0; i < 8; ++i) corners[i] = out.Corner(i);
  const std::optional<PixelBounds> none = c.HullImageBounds(corners);
  ASSERT_TRUE(none.has_value());
  EXPECT_TRUE(none->IsEmpty());
}

}  // namespace
}  // namespace etalon
