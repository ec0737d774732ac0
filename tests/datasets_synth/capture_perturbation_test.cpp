// The errors of stated conditions (datasets_synth/src/capture_perturbation.cpp): over many draws each is a
// Gaussian of the stated one-sigma size, and the stated camera and sun are the true ones moved by them.
#include "etalon/datasets_synth/capture_perturbation.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "etalon/core/error.h"

namespace etalon {
namespace {

constexpr std::uint64_t kSeed = 20260;
constexpr int kDraws = 4000;
// The sample sigma of n Gaussian draws is within 5 % of the true one with probability ≈ 1 − 6e-6 at n = 4000
// (its relative standard error is 1/√(2n) = 1.1 %).
constexpr double kSigmaTolerance = 0.05;

double Rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

CameraSpec TrueCamera() {
  CameraSpec c;
  c.position = Vec3(0.1, -0.35, 0.45);
  c.lookAt = Vec3(0.02, 0.01, 0.0);
  c.width = 640;
  c.height = 480;
  c.hfov_deg = 50;
  return c;
}

TEST(CapturePerturbation, DrawnErrorsHaveTheStatedSigmas) {
  const CaptureUncertainty u{0.003, 0.2, 0.003, 2};
  const Vec3 sun = glm::normalize(Vec3(0.3, -0.5, 0.8));
  Rng rng(kSeed);
  std::vector<double> shift, rotation, focal, sunAcross, sunAlong;
  for (int i = 0; i < kDraws; ++i) {
    const CapturePerturbation p = DrawCapturePerturbation(u, sun, rng);
    for (int k = 0; k < 3; ++k) shift.push_back(p.cameraShift_m[k]);
    for (int k = 0; k < 3; ++k) rotation.push_back(p.cameraRotation_deg[k]);
    focal.push_back(p.focalFactor - 1);
    sunAlong.push_back(glm::dot(p.sunRotation_deg, sun));
    // Two components across the sun direction, in a fixed basis.
    const Vec3 e1 = glm::normalize(glm::cross(sun, Vec3(0, 0, 1))), e2 = glm::cross(sun, e1);
    sunAcross.push_back(glm::dot(p.sunRotation_deg, e1));
    sunAcross.push_back(glm::dot(p.sunRotation_deg, e2));
  }
  SCOPED_TRACE(fmt::format("seed {}, {} draws", kSeed, kDraws));
  EXPECT_NEAR(Rms(shift) / u.cameraPosition_m, 1.0, kSigmaTolerance);
  EXPECT_NEAR(Rms(rotation) / u.cameraAngle_deg, 1.0, kSigmaTolerance);
  EXPECT_NEAR(Rms(focal) / u.focalRel, 1.0, kSigmaTolerance);
  EXPECT_NEAR(Rms(sunAcross) / u.sunAngle_deg, 1.0, kSigmaTolerance);
  EXPECT_LT(Rms(sunAlong), 1e-12);  // the sun turns across its direction only
}

// Applied: the stated camera's optical axis is off the true one by an angle whose mean square is 2σ² (the two
// components of the rotation across the axis), the focal length off by σ_f, the sun by 2σ² too; the position
// by σ per axis (to the file's rounding).
TEST(CapturePerturbation, StatedCameraAndSunAreOffByTheStatedSizes) {
  const CaptureUncertainty u{0.003, 0.2, 0.003, 2};
  const CameraSpec cam = TrueCamera();
  const SunSpec sun = SunFromAngles(130, 40);
  const Camera trueCamera(cam);
  Rng rng(kSeed + 1);
  std::vector<double> axis, roll, focal, sunTurn, shift;
  for (int i = 0; i < kDraws; ++i) {
    const CapturePerturbation p = DrawCapturePerturbation(u, sun.dirToSun, rng);
    const CameraSpec stated = PerturbedCamera(cam, p);
    const Camera c(stated);
    axis.push_back(Degrees(std::acos(std::clamp(glm::dot(c.forward(), trueCamera.forward()), -1.0, 1.0))));
    // Roll: the stated image's right vector out of the plane of the true right and the stated axis.
    roll.push_back(Degrees(std::asin(std::clamp(glm::dot(c.right(), trueCamera.up()), -1.0, 1.0))));
    focal.push_back(c.focal_px() / trueCamera.focal_px() - 1);
    const SunSpec s = PerturbedSun(sun, p);
    EXPECT_EQ(s.form, SunSpec::Form::kAngles);
    sunTurn.push_back(Degrees(std::acos(std::clamp(glm::dot(s.dirToSun, sun.dirToSun), -1.0, 1.0))));
    for (int k = 0; k < 3; ++k) shift.push_back(stated.position[k] - cam.position[k]);
  }
  SCOPED_TRACE(fmt::format("seed {}, {} draws", kSeed + 1, kDraws));
  EXPECT_NEAR(Rms(axis) / (std::sqrt(2.0) * u.cameraAngle_deg), 1.0, kSigmaTolerance);
  EXPECT_NEAR(Rms(roll) / u.cameraAngle_deg, 1.0, 2 * kSigmaTolerance);  // a small-angle measure of the roll
  EXPECT_NEAR(Rms(focal) / u.focalRel, 1.0, kSigmaTolerance);
  EXPECT_NEAR(Rms(sunTurn) / (std::sqrt(2.0) * u.sunAngle_deg), 1.0, kSigmaTolerance);
  EXPECT_NEAR(Rms(shift) / u.cameraPosition_m, 1.0, kSigmaTolerance);
}

TEST(CapturePerturbation, ZeroSizesStateTheTrueCapture) {
  const CameraSpec cam = TrueCamera();
  const SunSpec sun = SunFromAngles(130, 40);
  Rng rng(kSeed);
  const CapturePerturbation p = DrawCapturePerturbation(CaptureUncertainty{}, sun.dirToSun, rng);
  const Camera a(cam), b(PerturbedCamera(cam, p));
  EXPECT_EQ(b.position(), a.position());
  EXPECT_LT(glm::length(b.forward() - a.forward()), 1e-9);
  EXPECT_LT(glm::length(b.right() - a.right()), 1e-6);
  EXPECT_NEAR(b.focal_px(), a.focal_px(), 1e-6);
  EXPECT_EQ(PerturbedSun(sun, p).azimuth_deg, 130);
  EXPECT_EQ(PerturbedSun(sun, p).elevation_deg, 40);
}

TEST(CapturePerturbation, BadSizesAreInputErrors) {
  EXPECT_NO_THROW(ValidateCaptureUncertainty({0.003, 0.2, 0.003, 2}));
  for (const CaptureUncertainty& u : {CaptureUncertainty{-1, 0, 0, 0}, CaptureUncertainty{0, NAN, 0, 0},
                                      CaptureUncertainty{0, 0, 0.5, 0}, CaptureUncertainty{0, 0, 0, 45}}) {
    try {
      ValidateCaptureUncertainty(u);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.jsonPath(), "uncertainty");
    }
  }
}

}  // namespace
}  // namespace etalon
