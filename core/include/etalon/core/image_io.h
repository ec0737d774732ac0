// Image input and output (PNG and JPEG through libpng / libjpeg, every other format through OpenImageIO,
// loaded on first use), written atomically (a temporary beside the target, then rename),
// so a failed or interrupted write never leaves a partial file under the requested name.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace etalon {

// The quality a JPEG is written at unless the caller gives another (OpenImageIO's default).
inline constexpr int kDefaultJpegQuality = 98;

// Writes a CV_32FC3 (R, G, B) or CV_32F / CV_8U / CV_16U image. Float data to an 8/16-bit format is
// written as given (caller encodes). An 8-bit JPEG (.jpg, .jpeg) is written at `jpegQuality` (1–100).
// Throws InputError(path, "", problem) when the path is unwritable or the format is unknown.
void WriteImage(const std::string& path, const cv::Mat& image, int jpegQuality = kDefaultJpegQuality);

// Linear radiance → display: scaled by `exposure`, clamped to [0, 1], sRGB-encoded, quantised to
// `bits` (8 or 16). Returns CV_8UC3 or CV_16UC3 in R, G, B order.
cv::Mat EncodeDisplay(const cv::Mat& radianceRgb, double exposure, int bits);

// Reads an image of any format OpenImageIO knows as float, channels in R, G, B(, A) order, values in
// the file's own units (8-bit: 0–255, 16-bit: 0–65535, float: as stored). `bitDepth` receives 8, 16 or
// 32. Throws InputError(path, "", problem) for unreadable, corrupt or empty images, and — from the file's
// header, before decoding — for images over kMaxImagePixels or kMaxImageBytes (etalon/core/limits.h).
cv::Mat ReadImage(const std::string& path, int* bitDepth = nullptr);

// An image's size and channels (as ReadImage would return them) read from its header alone: no pixel is
// decoded, so it is cheap whatever the size the file declares. Throws InputError like ReadImage, except that
// the size limits are ReadImage's to check.
struct ImageInfo {
  int width = 0, height = 0, channels = 0;
};
ImageInfo ReadImageInfo(const std::string& path);

// A photo of a known camera, checked from its header before it is decoded: throws
// InputError(path, "", "the photo is WxH but SOURCE says camera wxh") unless it is width x height (`source`:
// the file that gives the camera, e.g. the conditions file).
void CheckPhotoSize(const std::string& path, int width, int height, const std::string& source);

// Lower-case file extension including the dot (".png").
std::string ExtensionOf(const std::string& path);

}  // namespace etalon
