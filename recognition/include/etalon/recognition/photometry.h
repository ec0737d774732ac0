// The photo's photometry: from its stored values back to linear luminance, the domain references live in.
#pragma once

#include <opencv2/core.hpp>

#include "etalon/recognition/conditions.h"

namespace etalon {

// photo: CV_32F, 1–4 channels (R, G, B[, A]), values in the file's own units (0–255 for 8-bit, 0–65535
// for 16-bit). Returns CV_32F linear luminance on [0, 1] (float photos: as stored).
cv::Mat LinearLuminance(const cv::Mat& photo, int bitDepth, const CameraResponse& response);

// The same photo as grey in its own units (no linearisation), for PSF and noise estimation.
cv::Mat GreyInPhotoUnits(const cv::Mat& photo);

}  // namespace etalon
