// The photometric fit (recognition/src/search/photometric_fit.h): a photo made of the model's own components
// with known gains is fitted exactly, wherever the template is placed, also cut by the photo's border.
#include "photometric_fit.h"

#include <gtest/gtest.h>

#include "etalon/core/rng.h"

namespace etalon::search {
namespace {

struct Synthetic {
  Reference ref;
  cv::Mat sky;
};

// A 40 × 30 level-1 template at full-resolution rect (100, 60), origin at (140, 90), with a random sunlit image,
// a sky image below it and a rectangular object.
Synthetic MakeTemplate(std::uint64_t seed) {
  Rng rng(seed);
  Synthetic s;
  s.ref.rect = cv::Rect(100, 60, 80, 60);
  s.ref.origin_px = Vec2(140, 90);
  s.ref.visible = true;
  s.ref.image.create(30, 40, CV_32F);
  s.sky.create(30, 40, CV_32F);
  s.ref.objectMask = cv::Mat::zeros(30, 40, CV_8U);
  s.ref.objectMask(cv::Rect(10, 8, 18, 12)).setTo(255);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      const double k = rng.Uniform(0.05, 0.3);
      s.sky.at<float>(y, x) = static_cast<float>(k);
      s.ref.image.at<float>(y, x) = static_cast<float>(k + rng.Uniform(0.0, 1.0));
    }
  s.ref.mask = s.ref.objectMask.clone();
  return s;
}

TEST(PhotometricFit, RecoversTheGainsOfAPhotoMadeOfTheComponents) {
  const std::uint64_t seed = 1213;
  const Synthetic s = MakeTemplate(seed);
  const double w[5] = {0.7, 2.5, 1.3, 0.4, 0.05};
  // The photo (level 1, 160 × 120) holds the template with its corner at level pixel (50 + 3, 30 − 2), i.e.
  // the model origin at full-resolution (146, 86).
  cv::Mat photo(120, 160, CV_32F, cv::Scalar(0.2));
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      const double o = s.ref.objectMask.at<unsigned char>(y, x) ? 1 : 0;
      const double r = s.ref.image.at<float>(y, x), k = s.sky.at<float>(y, x);
      photo.at<float>(28 + y, 53 + x) =
          static_cast<float>(w[0] * r * o + w[1] * k * o + w[2] * r * (1 - o) + w[3] * k * (1 - o) + w[4]);
    }
  const PhotometricFit fit = FitLightComponents(s.ref, s.sky, photo, 1, Vec2(146, 86));
  ASSERT_TRUE(fit.ok) << "seed " << seed;
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(fit.weights[i], w[i], 1e-4) << "weight " << i << ", seed " << seed;
  EXPECT_LT(cv::norm(fit.image, photo(cv::Rect(53, 28, 40, 30)), cv::NORM_INF), 1e-4);
}

TEST(PhotometricFit, ATemplateMostlyOutsideThePhotoOrMismatchedIsNotFitted) {
  const Synthetic s = MakeTemplate(7);
  const cv::Mat photo(120, 160, CV_32F, cv::Scalar(0.2));
  // Only a 2 × 2 corner of the template inside the photo: too few pixels.
  EXPECT_FALSE(FitLightComponents(s.ref, s.sky, photo, 1, Vec2(2 * 158 + 40, 2 * 118 + 30)).ok);
  // A twin of another size.
  EXPECT_FALSE(FitLightComponents(s.ref, s.sky(cv::Rect(0, 0, 20, 20)).clone(), photo, 1, Vec2(140, 90)).ok);
}

TEST(PhotometricFit, AFlatWindowGivesFiniteWeights) {
  // A photo and a template without any contrast: the system is singular, the SVD solve stays finite.
  Synthetic s = MakeTemplate(3);
  s.ref.image.setTo(0.5);
  s.sky.setTo(0.1);
  const cv::Mat photo(120, 160, CV_32F, cv::Scalar(0.3));
  const PhotometricFit fit = FitLightComponents(s.ref, s.sky, photo, 1, Vec2(140, 90));
  ASSERT_TRUE(fit.ok);
  EXPECT_TRUE(cv::checkRange(fit.image));
  EXPECT_LT(cv::norm(fit.image - 0.3, cv::NORM_INF), 1e-4);
}

}  // namespace
}  // namespace etalon::search
