// Tests of the noise estimate (§6.2.4: the noise variance from a region of constant background).
#include "etalon/recognition/noise.h"

#include <gtest/gtest.h>

#include <random>

namespace {

// Noise estimation must not be fooled by texture and edges filling most of the picture.
TEST(NoiseSigma, RobustToTextureAndEdges) {
  std::mt19937_64 rng(2718);
  SCOPED_TRACE("seed=2718");
  std::normal_distribution<double> nd(0.0, 1.0);
  cv::Mat img(256, 256, CV_32F);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      double v = 100.0 + 0.1 * x - 0.05 * y;                            // shading: the plane fit absorbs it
      if (x < 200) v += 40.0 * std::sin(0.7 * x) * std::cos(0.45 * y);  // texture over 78% of the picture
      if ((x / 23 + y / 31) % 2 == 0 && x < 200) v += 60.0;             // and a checkerboard of edges
      img.at<float>(y, x) = static_cast<float>(v + 3.0 * nd(rng));
    }
  cv::Rect where;
  const double s = etalon::EstimateNoiseSigma(img, &where);
  EXPECT_NEAR(s, 3.0, 0.3);
  EXPECT_GE(where.x, 192);
  // Noise-only picture: essentially unbiased (pooled over all tiles).
  cv::Mat pure(256, 256, CV_32F);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) pure.at<float>(y, x) = static_cast<float>(5.0 * nd(rng));
  EXPECT_NEAR(etalon::EstimateNoiseSigma(pure), 5.0, 0.1);
}

}  // namespace
