// PSF estimation from the photo itself (Ivanov & Batrakov 1995, §6.2.4) by the slanted-edge method
// (ISO 12233): the pipeline of edge detection, ESF, Gaussian and measured fits and the choice between them.
// See docs/psf.md for the derivations.
#include "etalon/recognition/psf.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "edge_detection.h"
#include "edge_model.h"
#include "esf.h"
#include "etalon/core/error.h"
#include "etalon/core/math.h"
#include "etalon/recognition/noise.h"
#include "gaussian_fit.h"
#include "grey_image.h"
#include "kernel_fit.h"
#include "measured_fit.h"

namespace etalon {
namespace {

// The edge as measured: its refined line, the pixel aperture along its normal, its ESF and the Gaussian
// fitted to that.
struct EdgeMeasurement {
  psf::EdgeLine line;
  psf::Aperture ap;
  psf::Esf esf;
  psf::GaussFit gf;
};

// Band half-width: start at 12 px, then 6 sigma + 5 (the ESF must reach both plateaus), re-fitting
// until it settles. The per-line centroid window narrows to 3 sigma + 2 once sigma is known, which cuts
// the noise in the centroids (ISO 12233 windows the LSF for the same reason). nullopt when the Gaussian
// fit fails or fewer than 10 lines locate the edge.
std::optional<EdgeMeasurement> MeasureEdge(const cv::Mat& g, const cv::Rect& region, const psf::Detection& det,
                                           double noise) {
  EdgeMeasurement em;
  em.line = det.line;
  double wMax = det.WMax(1.0);
  double W = std::min(wMax, 12.0);
  double wc = W;
  int linesUsed = 0;
  for (int pass = 0; pass < 4; ++pass) {
    for (int r = 0; r < 2; ++r) linesUsed = psf::RefineLine(g, region, em.line, wc);
    em.ap = psf::MakeAperture(em.line.nx, em.line.ny);
    em.esf = psf::BuildEsf(g, region, em.line, W);
    em.gf = psf::FitGaussian(em.esf, em.ap, noise);
    if (!em.gf.ok) return std::nullopt;
    wMax = det.WMax(em.gf.sigma);
    const double wNeed = std::clamp(6.0 * em.gf.sigma + 5.0, 10.0, wMax);
    const double wcNeed = std::clamp(3.0 * em.gf.sigma + 2.0, 3.0, wNeed);
    if (pass > 0 && std::abs(wNeed - W) < 1.0 && std::abs(wcNeed - wc) < 0.5) break;
    W = wNeed;
    wc = wcNeed;
  }
  if (linesUsed < 10) return std::nullopt;
  return em;
}

// A real edge: a contrast well above the noise, and a blur the band can hold.
bool IsRealEdge(const EdgeMeasurement& em, double noise) {
  const psf::GaussFit& gf = em.gf;
  const double level = std::abs(gf.a) + std::abs(gf.a + gf.c);
  if (!(gf.c > 5.0 * noise) || !(gf.c > 1e-6 * level) || gf.c <= 0.0) return false;
  return gf.sigma < em.esf.halfWidth / 3.0;
}

// Direction e = (-ny, nx) of the edge line, degrees in [0, 180) from +x towards +y.
double EdgeAngleDeg(const psf::EdgeLine& line) {
  double ang = std::atan2(line.nx, -line.ny) * 180.0 / kPi;
  ang = std::fmod(ang + 360.0, 180.0);
  return ang >= 180.0 ? 0.0 : ang;
}

// The Gaussian PSF of the fit, the measured PSF's kernel, and both kernels judged on the ESF
// (FitKernelEsf, over the bins the measured fit used): the measured PSF only when the Gaussian kernel is
// statistically inadequate (reduced chi^2 above 2) and the measured kernel halves the misfit — a Gaussian
// is smoother, separable and cheaper.
void ChooseModel(const EdgeMeasurement& em, double noise, PsfEstimate& est) {
  const psf::Esf& esf = em.esf;
  const psf::GaussFit& gf = em.gf;
  est.psf = MakeGaussianPsf(gf.sigma);
  const psf::MeasuredFit mf = psf::FitMeasured(esf, em.ap, noise, gf);
  std::vector<size_t> all_rows(esf.d.size());
  std::iota(all_rows.begin(), all_rows.end(), size_t{0});
  const std::vector<size_t>& rows = mf.ok ? mf.rows : all_rows;
  const std::vector<double> w = psf::BinWeights(esf, noise, gf.c);
  const psf::KernelFit kg = psf::FitKernelEsf(esf, rows, est.psf.kernel, em.line, gf.x0, em.ap, w);
  est.fitResidualGaussian = kg.ok ? kg.rms : gf.rms;
  est.fitResidualMeasured = est.fitResidualGaussian;
  if (!mf.ok) return;
  est.measuredKernel = KernelFromRadialProfile(mf.h, mf.dr);
  const psf::KernelFit km = psf::FitKernelEsf(esf, rows, est.measuredKernel, em.line, gf.x0, em.ap, w);
  if (!km.ok || !kg.ok) return;
  est.fitResidualMeasured = km.rms;
  const double redG = kg.chi2 / std::max(1.0, static_cast<double>(rows.size()) - 4.0);
  if (redG > 2.0 && km.chi2 < 0.5 * kg.chi2) {
    est.psf.kind = PsfModel::Kind::kMeasured;
    est.psf.kernel = est.measuredKernel;
  }
}

}  // namespace

PsfEstimate EstimatePsf(const cv::Mat& photo, std::optional<cv::Rect> roi) {
  PsfEstimate est;
  est.psf = MakeGaussianPsf(0.0);
  const cv::Mat g = psf::ToGreyFloat(photo, "photo");
  const cv::Rect full(0, 0, g.cols, g.rows);
  cv::Rect region = full;
  if (roi) {
    region = *roi & full;
    if (region.empty()) throw InputError("", "", "PSF region lies outside the photo");
  }
  est.noiseSigma = EstimateNoiseSigma(g, &est.flatRoi);
  const double noise = est.noiseSigma;

  const auto det = psf::DetectEdge(g, region, noise);
  if (!det) return est;
  const auto em = MeasureEdge(g, region, *det, noise);
  if (!em || !IsRealEdge(*em, noise)) return est;

  est.edgeFound = true;
  est.gaussianSigma_px = em->gf.sigma;
  est.edgeContrast = em->gf.c;
  est.edgeRoi = em->esf.bbox;
  est.edgeAngle_deg = EdgeAngleDeg(em->line);
  ChooseModel(*em, noise, est);
  return est;
}

}  // namespace etalon
