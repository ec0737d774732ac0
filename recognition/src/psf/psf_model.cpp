// PSF kernels (Gaussian and measured radial profile) and blurring by them (§6.2.4).
#include "etalon/recognition/psf_model.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "etalon/core/error.h"
#include "etalon/core/gaussian.h"

namespace etalon {
namespace {

cv::Mat IdentityKernel() {
  cv::Mat k = cv::Mat::zeros(3, 3, CV_32F);
  k.at<float>(1, 1) = 1.0f;
  return k;
}

// Radius (px, at least 1) enclosing 99.9% of the volume 2 pi int h(r) r dr of the profile hp sampled every
// dr (the central disc r < dr/2 weighs 1/8 of the ring at r = dr).
int VolumeRadius(const std::vector<double>& hp, double dr) {
  std::vector<double> cum(hp.size() + 1, 0.0);
  for (size_t k = 0; k < hp.size(); ++k) cum[k + 1] = cum[k] + hp[k] * (k == 0 ? 0.125 : static_cast<double>(k));
  const double total = cum.back();
  double rr = 1.0;
  if (total > 0.0)
    for (size_t k = 0; k <= hp.size(); ++k)
      if (cum[k] >= 0.999 * total) {
        rr = static_cast<double>(k) * dr;
        break;
      }
  return std::clamp(static_cast<int>(std::ceil(rr)), 1, 4096);
}

}  // namespace

cv::Mat MakeGaussianKernel(double sigma_px) {
  // A PSF kernel has at least 3 taps (radius >= 1), so the identity is {0, 1, 0}.
  if (GaussianKernelRadius(sigma_px) == 0) {
    cv::Mat k = cv::Mat::zeros(3, 1, CV_32F);
    k.at<float>(1, 0) = 1.0f;
    return k;
  }
  cv::Mat k;
  GaussianKernel1D(sigma_px).convertTo(k, CV_32F);
  return k;
}

PsfModel MakeGaussianPsf(double sigma_px) {
  PsfModel m;
  m.kind = PsfModel::Kind::kGaussian;
  m.sigma_px = std::isfinite(sigma_px) && sigma_px > 0 ? sigma_px : 0.0;
  const cv::Mat k = MakeGaussianKernel(m.sigma_px);
  m.kernel = k * k.t();
  return m;
}

cv::Mat BlurWithPsf(const cv::Mat& image, const PsfModel& psf) {
  if (image.empty()) return cv::Mat();
  if (psf.kind == PsfModel::Kind::kGaussian || psf.kernel.empty()) return GaussianBlur(image, psf.sigma_px);
  cv::Mat src;
  image.convertTo(src, CV_32F);
  cv::Mat k;
  psf.kernel.convertTo(k, CV_32F);
  if (k.channels() != 1) throw InputError("", "", "PSF kernel must have one channel");
  // Odd size so the PSF centre is a pixel; then flip: filter2D correlates, a PSF convolves.
  if (k.rows % 2 == 0 || k.cols % 2 == 0) {
    cv::Mat padded = cv::Mat::zeros(k.rows | 1, k.cols | 1, CV_32F);
    k.copyTo(padded(cv::Rect(0, 0, k.cols, k.rows)));
    k = padded;
  }
  cv::Mat kf;
  cv::flip(k, kf, -1);
  cv::Mat dst;
  cv::filter2D(src, dst, CV_32F, kf, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
  return dst;
}

cv::Mat KernelFromRadialProfile(const std::vector<double>& h, double dr, int radius_px) {
  if (h.empty() || !(dr > 0.0) || !std::isfinite(dr)) return IdentityKernel();
  std::vector<double> hp(h.size());
  for (size_t k = 0; k < h.size(); ++k) hp[k] = std::isfinite(h[k]) ? std::max(0.0, h[k]) : 0.0;
  auto value = [&](double r) {
    const double u = r / dr;
    const size_t k = static_cast<size_t>(u);
    if (k >= hp.size()) return 0.0;
    const double f = u - static_cast<double>(k);
    const double next = k + 1 < hp.size() ? hp[k + 1] : 0.0;
    return hp[k] * (1.0 - f) + next * f;
  };
  if (radius_px < 0) radius_px = VolumeRadius(hp, dr);
  radius_px = std::clamp(radius_px, 1, 4096);
  const int size = 2 * radius_px + 1;
  cv::Mat k(size, size, CV_32F);
  double sum = 0;
  std::vector<double> vals(static_cast<size_t>(size) * static_cast<size_t>(size));
  for (int i = 0; i < size; ++i)
    for (int j = 0; j < size; ++j) {
      const double v = value(std::hypot(i - radius_px, j - radius_px));
      vals[static_cast<size_t>(i) * static_cast<size_t>(size) + static_cast<size_t>(j)] = v;
      sum += v;
    }
  if (!(sum > 0.0)) return IdentityKernel();
  for (int i = 0; i < size; ++i)
    for (int j = 0; j < size; ++j)
      k.at<float>(i, j) =
          static_cast<float>(vals[static_cast<size_t>(i) * static_cast<size_t>(size) + static_cast<size_t>(j)] / sum);
  return k;
}

}  // namespace etalon
