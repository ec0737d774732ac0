#include "photometric_fit.h"

#include <cmath>

namespace etalon::search {

PhotometricFit FitLightComponents(const Reference& full, const cv::Mat& sky, const cv::Mat& photoLevel, int level,
                                  const Vec2& origin_px) {
  PhotometricFit fit;
  if (full.image.empty() || sky.size() != full.image.size() || full.objectMask.size() != full.image.size()) return fit;
  const double s = std::ldexp(1.0, level);
  const Vec2 d = full.origin_px - Vec2(full.rect.x, full.rect.y);
  const int u = static_cast<int>(std::lround((origin_px.x - d.x) / s));
  const int v = static_cast<int>(std::lround((origin_px.y - d.y) / s));
  const cv::Rect placed(u, v, full.image.cols, full.image.rows);
  const cv::Rect inside = placed & cv::Rect(0, 0, photoLevel.cols, photoLevel.rows);
  if (inside.area() < 32) return fit;
  // Normal equations of the 5-parameter model, accumulated in double over the pixels inside the photo.
  cv::Matx<double, 5, 5> ata = cv::Matx<double, 5, 5>::zeros();
  cv::Vec<double, 5> atb = cv::Vec<double, 5>::all(0.0);
  auto regressors = [&](int x, int y) {
    const double r = full.image.at<float>(y, x), k = sky.at<float>(y, x);
    const double o = full.objectMask.at<unsigned char>(y, x) ? 1.0 : 0.0;
    return cv::Vec<double, 5>(r * o, k * o, r * (1 - o), k * (1 - o), 1.0);
  };
  for (int y = inside.y; y < inside.y + inside.height; ++y) {
    const float* p = photoLevel.ptr<float>(y);
    for (int x = inside.x; x < inside.x + inside.width; ++x) {
      if (!full.fixedMask.empty() && full.fixedMask.at<unsigned char>(y - v, x - u)) continue;  // not the candidate's
      const cv::Vec<double, 5> a = regressors(x - u, y - v);
      ata += a * a.t();
      atb += a * static_cast<double>(p[x]);
    }
  }
  // A component the window lacks (no object pixel, or no sky difference) leaves the system singular: the
  // SVD solve gives the least-norm weights, which keep the others' fit.
  cv::Vec<double, 5> w;
  if (!cv::solve(ata, atb, w, cv::DECOMP_SVD)) return fit;
  for (int i = 0; i < 5; ++i) {
    if (!std::isfinite(w[i])) return fit;
    fit.weights[i] = w[i];
  }
  fit.image.create(full.image.size(), CV_32F);
  for (int y = 0; y < full.image.rows; ++y) {
    float* out = fit.image.ptr<float>(y);
    for (int x = 0; x < full.image.cols; ++x) out[x] = static_cast<float>(regressors(x, y).dot(w));
  }
  fit.ok = true;
  return fit;
}

}  // namespace etalon::search
