// Finding the straight edge the PSF is measured across: the dominant edge of a region (gradient,
// non-maximum suppression, Hough transform) and its sub-pixel line by the per-line derivative centroids
// of ISO 12233.
#pragma once

#include <cstddef>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace etalon::psf {

// Edge geometry. Line: n . p = rho with unit normal n pointing from the dark to the bright side;
// along-edge coordinate t = e . p with e = (-ny, nx). The usable segment is t in [t0, t1].
struct EdgeLine {
  double nx = 1.0, ny = 0.0, rho = 0.0;
  double t0 = 0.0, t1 = 0.0;
  double D(double x, double y) const { return nx * x + ny * y - rho; }
  double T(double x, double y) const { return -ny * x + nx * y; }
};

struct Detection {
  EdgeLine line;
  std::vector<double> other_d;  // |distance| to the line of strong gradient points beside it (sorted)
  size_t support = 0;

  // Largest band half-width that keeps the ESF clear of other edges, given the current blur estimate:
  // a point farther than 3 sigma + 4 px is not part of this edge's own (noisy) gradient ridge, and the
  // band must also stay 3 sigma away from it. A few stray points (5% of the support) are tolerated.
  double WMax(double sigma) const;
};

// Dominant straight edge of g (grey CV_32F) inside `region`: gradient of the lightly smoothed image,
// non-maximum suppression, a Hough transform voted by gradient magnitude around each point's own
// gradient direction, then the longest contiguous run of supporting points on the peak line. `noise` is
// the photo's noise sigma (it sets the gradient threshold). nullopt when there is no usable edge.
std::optional<Detection> DetectEdge(const cv::Mat& g, const cv::Rect& region, double noise);

// ISO 12233 per-line edge location: along each row (edge closer to vertical) or column, the centroid of
// the Hamming-windowed derivative within halfWidth of the line; then a robust least-squares line through
// the centroids. Returns the number of lines used (the line is left unchanged when too few).
int RefineLine(const cv::Mat& g, const cv::Rect& region, EdgeLine& line, double halfWidth);

}  // namespace etalon::psf
