// Normalised cross-correlation of a reference with the photo (§6.2, OpenCV matchTemplate), guarded.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace etalon {

// TM_CCOEFF_NORMED of `templ` over `image` (both CV_32F). Flat windows (zero variance in the image or
// the template) give 0, never NaN/inf; values are clamped to [−1, 1]. Empty when templ is larger than
// image or flat.
cv::Mat CorrelateNormed(const cv::Mat& image, const cv::Mat& templ);

// The correlation coefficient of `templ` over `image` (both CV_32F) over the pixels both supports admit
// (CV_8U, non-zero: use; `imageSupport` the image's size, `templSupport` the template's): at each placement
// the means, energies and products are taken over the overlap of the template's support with the image's
// support under it — the masked normalised cross-correlation of Padfield (IEEE TIP 2012), as six plain
// correlations (OpenCV TM_CCORR) of the masked image, its square and its mask with the masked template, its
// square and its mask. A placement whose overlap is below minOverlap × the template's support, or flat over
// it, gives 0; never NaN/inf, clamped to [−1, 1]. Empty when templ is larger than image.
cv::Mat CorrelateNormedMasked(const cv::Mat& image, const cv::Mat& templ, const cv::Mat& imageSupport,
                              const cv::Mat& templSupport, double minOverlap);

struct Peak {
  cv::Point2d at;  // sub-pixel position in the correlation map
  cv::Point cell;  // integer maximum
  double score = 0;
};

// The `k` best local maxima at least `minDistance` cells apart, best first, sub-pixel refined.
std::vector<Peak> FindPeaks(const cv::Mat& corr, int k, int minDistance);

// Sub-pixel peak by a separable parabola through the 3×3 neighbourhood (clamped to ±0.5 cell).
cv::Point2d SubpixelPeak(const cv::Mat& corr, cv::Point p);

// Vertex of the parabola through (−h, a), (0, b), (h, c): its abscissa offset and value.
void ParabolaVertex(double a, double b, double c, double h, double& offset, double& value);

}  // namespace etalon
