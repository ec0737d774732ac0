#include "etalon/recognition/correlation.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace etalon {

cv::Mat CorrelateNormed(const cv::Mat& image, const cv::Mat& templ) {
  if (templ.empty() || image.cols < templ.cols || image.rows < templ.rows) return {};
  cv::Scalar mean, sd;
  cv::meanStdDev(templ, mean, sd);
  // A template of (numerically) constant brightness correlates with nothing.
  if (!(sd[0] > 1e-7 * (std::fabs(mean[0]) + 1e-12))) return {};
  cv::Mat r;
  cv::matchTemplate(image, templ, r, cv::TM_CCOEFF_NORMED);
  // OpenCV divides by the window's energy: flat photo windows give 0/0 or a huge value. Recompute the
  // window variance and zero those cells; clamp the rest to [−1, 1].
  cv::Mat s1, s2;
  cv::integral(image, s1, s2, CV_64F, CV_64F);
  const double n = static_cast<double>(templ.total());
  for (int i = 0; i < r.rows; ++i) {
    float* rp = r.ptr<float>(i);
    for (int j = 0; j < r.cols; ++j) {
      const int i1 = i + templ.rows, j1 = j + templ.cols;
      const double sum = s1.at<double>(i1, j1) - s1.at<double>(i, j1) - s1.at<double>(i1, j) + s1.at<double>(i, j);
      const double sum2 = s2.at<double>(i1, j1) - s2.at<double>(i, j1) - s2.at<double>(i1, j) + s2.at<double>(i, j);
      const double var = sum2 / n - (sum / n) * (sum / n);
      const double m = std::fabs(sum / n);
      float v = rp[j];
      if (!(var > 1e-10 * (m * m + 1e-12)) || !std::isfinite(v)) v = 0.f;
      rp[j] = std::clamp(v, -1.f, 1.f);
    }
  }
  return r;
}

namespace {

cv::Mat Ccorr(const cv::Mat& image, const cv::Mat& templ) {
  cv::Mat r;
  cv::matchTemplate(image, templ, r, cv::TM_CCORR);
  return r;
}

}  // namespace

cv::Mat CorrelateNormedMasked(const cv::Mat& image, const cv::Mat& templ, const cv::Mat& imageSupport,
                              const cv::Mat& templSupport, double minOverlap) {
  if (templ.empty() || image.cols < templ.cols || image.rows < templ.rows) return {};
  cv::Mat mi, mt;
  imageSupport.convertTo(mi, CV_32F, 1.0 / 255.0);
  cv::threshold(mi, mi, 0.0, 1.0, cv::THRESH_BINARY);
  templSupport.convertTo(mt, CV_32F, 1.0 / 255.0);
  cv::threshold(mt, mt, 0.0, 1.0, cv::THRESH_BINARY);
  // Each side centred on its own supported mean first: the sums below then stay small and their
  // differences do not cancel in single precision.
  const double ci = cv::countNonZero(imageSupport) ? cv::mean(image, imageSupport)[0] : 0.0;
  const double ct = cv::countNonZero(templSupport) ? cv::mean(templ, templSupport)[0] : 0.0;
  const cv::Mat I = (image - ci).mul(mi), T = (templ - ct).mul(mt);
  const cv::Mat n = Ccorr(mi, mt), sI = Ccorr(I, mt), sI2 = Ccorr(I.mul(I), mt);
  const cv::Mat sT = Ccorr(mi, T), sT2 = Ccorr(mi, T.mul(T)), sIT = Ccorr(I, T);
  const double need = std::max(2.0, minOverlap * cv::countNonZero(templSupport));
  cv::Mat r(n.size(), CV_32F);
  for (int y = 0; y < r.rows; ++y) {
    float* rp = r.ptr<float>(y);
    for (int x = 0; x < r.cols; ++x) {
      const double k = std::round(n.at<float>(y, x));  // a count: the correlation of two 0/1 masks
      double v = 0;
      if (k >= need) {
        const double a = sI.at<float>(y, x), b = sT.at<float>(y, x);
        const double ii = sI2.at<float>(y, x), tt = sT2.at<float>(y, x), it = sIT.at<float>(y, x);
        const double vi = ii - a * a / k, vt = tt - b * b / k;
        // Flat over the overlap (relative to the pixels' own energy there): no correlation.
        if (vi > 1e-7 * (ii + 1e-30) && vt > 1e-7 * (tt + 1e-30)) v = (it - a * b / k) / std::sqrt(vi * vt);
      }
      rp[x] = std::isfinite(v) ? static_cast<float>(std::clamp(v, -1.0, 1.0)) : 0.f;
    }
  }
  return r;
}

void ParabolaVertex(double a, double b, double c, double h, double& offset, double& value) {
  const double den = a - 2 * b + c;
  if (!(den < 0)) {  // not a maximum: keep the centre
    offset = 0;
    value = b;
    return;
  }
  double t = 0.5 * (a - c) / den;  // in units of h
  t = std::clamp(t, -1.0, 1.0);
  offset = t * h;
  value = b - 0.25 * (a - c) * t;
}

cv::Point2d SubpixelPeak(const cv::Mat& corr, cv::Point p) {
  cv::Point2d s(p.x, p.y);
  auto at = [&](int y, int x) { return static_cast<double>(corr.at<float>(y, x)); };
  double off, val;
  if (p.x > 0 && p.x + 1 < corr.cols) {
    ParabolaVertex(at(p.y, p.x - 1), at(p.y, p.x), at(p.y, p.x + 1), 1, off, val);
    s.x += std::clamp(off, -0.5, 0.5);
  }
  if (p.y > 0 && p.y + 1 < corr.rows) {
    ParabolaVertex(at(p.y - 1, p.x), at(p.y, p.x), at(p.y + 1, p.x), 1, off, val);
    s.y += std::clamp(off, -0.5, 0.5);
  }
  return s;
}

std::vector<Peak> FindPeaks(const cv::Mat& corr, int k, int minDistance) {
  std::vector<Peak> peaks;
  if (corr.empty()) return peaks;
  cv::Mat work = corr.clone();
  for (int n = 0; n < k; ++n) {
    double maxv;
    cv::Point maxp;
    cv::minMaxLoc(work, nullptr, &maxv, nullptr, &maxp);
    if (!(maxv > -1.0)) break;
    Peak pk;
    pk.cell = maxp;
    pk.score = corr.at<float>(maxp);
    pk.at = SubpixelPeak(corr, maxp);
    peaks.push_back(pk);
    // Suppress the neighbourhood so the next maximum is a different place.
    const cv::Rect sup(maxp.x - minDistance, maxp.y - minDistance, 2 * minDistance + 1, 2 * minDistance + 1);
    work(sup & cv::Rect(0, 0, work.cols, work.rows)).setTo(-2.0f);
  }
  return peaks;
}

}  // namespace etalon
