// The edge-spread function (ESF) of ISO 12233: every pixel of a band along the edge projected onto the
// edge normal and binned at 1/4 px (4x oversampling), with the clipping the band shows.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "edge_detection.h"
#include "edge_model.h"

namespace etalon::psf {

inline constexpr double kBin = 0.25;  // ESF bin width along the normal, px

// The 4x oversampled ESF. Each bin keeps its mean distance, so the models are evaluated where the data
// really are; empty bins are left out.
struct Esf {
  std::vector<double> d, v, n;  // per bin: mean signed distance d = n . p - rho, mean value, pixel count
  Clip clip;                    // saturation seen in the band (Clip::s is left for the fit to set)
  cv::Rect bbox;                // bounding box of the pixels used
  double halfWidth = 0.0;       // the band |d| < halfWidth
};

// The ESF of g (grey CV_32F) over the band |d| < halfWidth along the segment [t0, t1] of `line`, inside
// `region`. Empty (no bins) when the band holds no pixel.
Esf BuildEsf(const cv::Mat& g, const cv::Rect& region, const EdgeLine& line, double halfWidth);

// Weights 1 / variance of the bins' means for a photo of noise sigma `noise` and edge contrast `contrast`.
std::vector<double> BinWeights(const Esf& esf, double noise, double contrast);

}  // namespace etalon::psf
