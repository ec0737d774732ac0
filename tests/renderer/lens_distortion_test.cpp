// Lens distortion (renderer/src/lens_distortion.cpp): the forward map against OpenCV's, its Jacobian against
// finite differences, the inverse's convergence over every valid image, and the rule that refuses absurd
// coefficients (folds, and stretch beyond any lens).
#include "etalon/renderer/lens_distortion.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>
#include <vector>

namespace etalon {
namespace {

// Realistic lenses: a wide-angle barrel with tangential decentring, a telephoto pincushion, a calibration
// with all five terms, and the test's strong barrel (k1 = −0.2).
struct Lens {
  LensDistortion d;
  int width, height;
  double focal_px;
};
std::vector<Lens> ValidLenses() {
  return {{{-0.28, 0.09, 0.0012, -0.0008, -0.012}, 640, 480, 520},
          {{0.06, 0.01, 0, 0, 0}, 800, 600, 2400},
          {{-0.11, 0.05, -0.002, 0.003, -0.01}, 1280, 960, 1100},
          {{-0.2, 0, 0, 0, 0}, 320, 240, 300}};
}

TEST(LensDistortion, DistortAgreesWithOpenCv) {
  const unsigned seed = 20260417;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  for (const Lens& l : ValidLenses()) {
    const LensDistortion& d = l.d;
    std::vector<cv::Point3d> pts;
    for (int k = 0; k < 500; ++k) pts.emplace_back(u(rng), u(rng), 1.0);
    std::vector<cv::Point2d> cvPx;
    cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Matx33d::eye(),
                      std::vector<double>{d.k1, d.k2, d.p1, d.p2, d.k3}, cvPx);
    for (size_t k = 0; k < pts.size(); ++k) {
      const Vec2 q = d.Distort(Vec2(pts[k].x, pts[k].y));
      EXPECT_NEAR(q.x, cvPx[k].x, 1e-14) << "seed " << seed << " point " << k;
      EXPECT_NEAR(q.y, cvPx[k].y, 1e-14) << "seed " << seed << " point " << k;
    }
  }
}

TEST(LensDistortion, JacobianIsTheMapsDerivativeAndSymmetric) {
  const unsigned seed = 77;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  for (const Lens& l : ValidLenses())
    for (int k = 0; k < 200; ++k) {
      const Vec2 p(u(rng), u(rng));
      const double h = 1e-6;
      const Vec2 dx = (l.d.Distort(p + Vec2(h, 0)) - l.d.Distort(p - Vec2(h, 0))) / (2 * h);
      const Vec2 dy = (l.d.Distort(p + Vec2(0, h)) - l.d.Distort(p - Vec2(0, h))) / (2 * h);
      const LensDistortion::Jacobian j = l.d.JacobianAt(p);
      EXPECT_NEAR(j.xx, dx.x, 1e-8) << "seed " << seed;
      EXPECT_NEAR(j.xy, dx.y, 1e-8) << "seed " << seed;  // ∂y'/∂x
      EXPECT_NEAR(j.xy, dy.x, 1e-8) << "seed " << seed;  // ∂x'/∂y: the same
      EXPECT_NEAR(j.yy, dy.y, 1e-8) << "seed " << seed;
      // The radial slope is the Jacobian along the radius when there is no tangential term.
      LensDistortion radial = l.d;
      radial.p1 = radial.p2 = 0;
      const LensDistortion::Jacobian jr = radial.JacobianAt(p);
      const Vec2 e = glm::normalize(p);
      EXPECT_NEAR(e.x * (jr.xx * e.x + jr.xy * e.y) + e.y * (jr.xy * e.x + jr.yy * e.y),
                  radial.RadialSlope(glm::length(p)), 1e-12);
    }
}

// Every pixel position of each valid image, and points between them, inverts to the tolerance, and the
// inverse lies inside the image's ideal extent.
TEST(LensDistortion, InverseConvergesOverTheWholeValidImage) {
  for (const Lens& l : ValidLenses()) {
    ASSERT_EQ(DistortionProblem(l.d, l.width, l.height, l.focal_px), "");
    const std::optional<IdealExtent> e = IdealImageExtent(l.d, l.width, l.height, l.focal_px);
    ASSERT_TRUE(e.has_value());
    const double cx = 0.5 * (l.width - 1), cy = 0.5 * (l.height - 1);
    for (double v = -0.5; v <= l.height - 0.5; v += 0.5)
      for (double x = -0.5; x <= l.width - 0.5; x += 0.5) {
        const Vec2 q((x - cx) / l.focal_px, (v - cy) / l.focal_px);
        const LensDistortion::Inverse inv = l.d.Undistort(q);
        ASSERT_TRUE(inv.converged) << "pixel (" << x << ", " << v << ")";
        ASSERT_LE(glm::length(l.d.Distort(inv.ideal) - q), 2 * kUndistortTolerance);
        ASSERT_TRUE(inv.ideal.x > e->lo.x && inv.ideal.x < e->hi.x && inv.ideal.y > e->lo.y && inv.ideal.y < e->hi.y);
      }
  }
}

TEST(LensDistortion, NoDistortionIsTheIdentity) {
  const LensDistortion none;
  EXPECT_TRUE(none.IsNone());
  const Vec2 q(0.3, -0.2);
  EXPECT_EQ(none.Distort(q), q);
  EXPECT_EQ(none.Undistort(q).ideal, q);
  EXPECT_TRUE(none.Undistort(q).converged);
  EXPECT_EQ(DistortionProblem(none, 640, 480, 100), "");  // any view, even 145° wide
}

// Each rule, with the message the parser passes on (camera.distortion: ...).
TEST(LensDistortion, AbsurdCoefficientsAreRefusedWithTheReason) {
  // k1 = 1e6 never folds (r + 10⁶ r³ only grows) but squeezes a 60° view into its central 1°.
  EXPECT_EQ(DistortionProblem({1e6, 0, 0, 0, 0}, 640, 480, 554),
            "stretches the image 428 times at ideal point (-0.008806, -0.008041) (normalised), in the image's "
            "extent: no lens distorts by more than a factor of 10");
  // k1 = −1 on a 90° view: r (1 − r²) peaks at r' = 0.385, short of the image's corners (r' = 1.25).
  EXPECT_EQ(DistortionProblem({-1, 0, 0, 0, 0}, 640, 480, 320),
            "folds the image: no ray reaches image point (-0.5, -0.5) px (the inverse of the distortion does not "
            "converge); lens distortion must map the image one-to-one");
  // k1 = −0.3 folds at r = 1/√0.9 = 1.054. At f = 572 px the corners invert (r ≈ 0.95) but the extent's
  // margin reaches the fold; at f = 580 px it stops short of it but shrinks the image 12.6-fold there.
  const std::string radial = DistortionProblem({-0.3, 0, 0, 0, 0}, 640, 480, 572);
  EXPECT_EQ(radial.rfind("folds the image: d(r (1 + k1 r^2 + k2 r^4 + k3 r^6))/dr = -", 0), 0u) << radial;
  EXPECT_NE(radial.find(" <= 0 at r = 1.054, in the image's extent (which reaches r = "), std::string::npos) << radial;
  const std::string shrink = DistortionProblem({-0.3, 0, 0, 0, 0}, 640, 480, 580);
  EXPECT_EQ(shrink.rfind("shrinks the image 12.6 times at ideal point (", 0), 0u) << shrink;
  EXPECT_EQ(DistortionProblem({-0.3, 0, 0, 0, 0}, 640, 480, 600), "");
  // A decentring term of 0.088 folds a 90° view in its extent's corner (the Jacobian turns indefinite).
  const std::string tangential = DistortionProblem({0, 0, 0.088, 0, 0}, 640, 480, 320);
  EXPECT_EQ(tangential.rfind("folds the image: the Jacobian of the distortion has the eigenvalue -", 0), 0u)
      << tangential;
  EXPECT_EQ(DistortionProblem({0, 0, 0.08, 0, 0}, 640, 480, 320), "");
  // The test photos' barrel is a lens over a 60° view and none over a 130° one.
  EXPECT_EQ(DistortionProblem({-0.2, 0, 0, 0, 0}, 320, 240, 277.1), "");
  EXPECT_NE(DistortionProblem({-0.2, 0, 0, 0, 0}, 640, 480, 150), "");
}

}  // namespace
}  // namespace etalon
