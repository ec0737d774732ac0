// Image input and output (PNG and JPEG through libpng / libjpeg, every other format through OpenImageIO,
// loaded on first use), written atomically (a temporary beside the target, then rename),
// so a failed or interrupted write never leaves a partial file under the requested name.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace etalon {

// Writes a CV_32FC3 (R, G, B) or CV_32F / CV_8U / CV_16U image. Float data to an 8/16-bit format is
// written as given (caller encodes). Throws InputError(path, "", problem) when the path is unwritable or
// the format is unknown.
void WriteImage(const std::string& path, const cv::Mat& image);

// Linear radiance → display: scaled by `exposure`, clamped to [0, 1], sRGB-encoded, quantised to
// `bits` (8 or 16). Returns CV_8UC3 or CV_16UC3 in R, G, B order.
cv::Mat EncodeDisplay(const cv::Mat& radianceRgb, double exposure, int bits);

// Reads an image of any format OpenImageIO knows as float, channels in R, G, B(, A) order, values in
// the file's own units (8-bit: 0–255, 16-bit: 0–65535, float: as stored). `bitDepth` receives 8, 16 or
// 32. Throws InputError(path, "", problem) for unreadable, corrupt or empty images.
cv::Mat ReadImage(const std::string& path, int* bitDepth = nullptr);

// Lower-case file extension including the dot (".png").
std::string ExtensionOf(const std::string& path);

}  // namespace etalon
