// The images a render returns: Shade()'s lit image, and Render()'s with the per-pixel outputs (AOVs) of the
// centre sample.
#pragma once

#include <opencv2/core.hpp>

#include "etalon/renderer/render_stats.h"

namespace etalon {

struct ShadedImage {
  cv::Mat radiance;  // CV_32FC3, linear radiance, channels in R, G, B order
  cv::Mat shadow;  // CV_8U: 255 where the visible point receives no direct sunlight, 0 where it does or nothing is hit
  RenderStats stats;
};

struct RenderOutput {
  cv::Mat radiance;  // CV_32FC3 (R, G, B)
  cv::Mat id;        // CV_16U
  cv::Mat shadow;    // CV_8U
  cv::Mat depth;     // CV_32F, inf where nothing is hit
  cv::Mat normal;    // CV_32FC3 (x, y, z), 0 where nothing is hit
  RenderStats stats;
};

}  // namespace etalon
