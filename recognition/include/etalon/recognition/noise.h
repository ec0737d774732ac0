// Noise of a photo, measured from its flattest region (Ivanov & Batrakov 1995, §6.2.4: the noise variance
// comes from a region of constant background).
#pragma once

#include <opencv2/core.hpp>

namespace etalon {

// Noise standard deviation of the flattest region, in the image's own units: the image is tiled, a plane
// is fitted per tile and the residual standard deviation taken; the flat tiles are then selected robustly
// (recognition/src/psf/noise.cpp) so that edges, texture and clipped regions do not count. grey: any depth,
// 1, 3 (BGR) or 4 (BGRA) channels (converted to grey float); empty gives 0. `where` (optional) receives a
// representative tile.
double EstimateNoiseSigma(const cv::Mat& grey, cv::Rect* where = nullptr);

}  // namespace etalon
