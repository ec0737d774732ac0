#include "kernel_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>

#include "grey_image.h"

namespace etalon::psf {

KernelFit FitKernelEsf(const Esf& esf, const std::vector<size_t>& rows, const cv::Mat& kernel, const EdgeLine& line,
                       double x0, const Aperture& ap, const std::vector<double>& w) {
  KernelFit out;
  if (rows.size() < 4 || kernel.empty()) return out;
  double kmax = 0;
  cv::minMaxLoc(kernel, nullptr, &kmax);
  std::vector<std::pair<double, double>> taps;  // (offset along the normal, weight)
  const int cy = kernel.rows / 2, cx = kernel.cols / 2;
  for (int i = 0; i < kernel.rows; ++i)
    for (int j = 0; j < kernel.cols; ++j) {
      const double k = Px(kernel, i, j);
      if (k > 1e-7 * kmax) taps.emplace_back(line.nx * (j - cx) + line.ny * (i - cy), k);
    }
  Eigen::Matrix2d ata = Eigen::Matrix2d::Zero();
  Eigen::Vector2d atb = Eigen::Vector2d::Zero();
  std::vector<double> shape(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    const double d = esf.d[rows[r]] - x0;
    double sh = 0;
    for (const auto& [off, k] : taps) sh += k * ApertureStep(d - off, ap);
    shape[r] = sh;
    const Eigen::Vector2d row(1.0, sh);
    ata += w[rows[r]] * row * row.transpose();
    atb += w[rows[r]] * esf.v[rows[r]] * row;
  }
  const Eigen::Vector2d ac = ata.ldlt().solve(atb);
  if (!ac.allFinite()) return out;
  double sr = 0, sn = 0;
  for (size_t r = 0; r < rows.size(); ++r) {
    const double res = ac(0) + ac(1) * shape[r] - esf.v[rows[r]];
    out.chi2 += w[rows[r]] * res * res;
    sr += esf.n[rows[r]] * res * res;
    sn += esf.n[rows[r]];
  }
  out.rms = std::sqrt(sr / std::max(sn, 1.0));
  out.ok = std::isfinite(out.chi2) && std::isfinite(out.rms);
  return out;
}

}  // namespace etalon::psf
