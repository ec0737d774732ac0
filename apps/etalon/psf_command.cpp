// `etalon psf --photo P [--roi x,y,w,h]`: the photo's blur and noise (§6.2.4).
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "etalon/core/error.h"
#include "etalon/core/image_io.h"
#include "etalon/recognition/photometry.h"
#include "etalon/recognition/psf.h"
#include "photo_input.h"

namespace etalon::app {
namespace {

struct PsfArgs {
  std::string photo;
  std::vector<int> roi;
};

int RunPsf(const PsfArgs& a) {
  int bits = 8;
  const cv::Mat photo = ReadPhoto(a.photo, &bits);
  std::optional<cv::Rect> roi;
  if (!a.roi.empty()) {
    const cv::Rect r(a.roi[0], a.roi[1], a.roi[2], a.roi[3]);
    if (r.width < 8 || r.height < 8 || (r & cv::Rect(0, 0, photo.cols, photo.rows)) != r)
      throw InputError("", "--roi",
                       fmt::format("must be at least 8x8 and inside the {}x{} photo", photo.cols, photo.rows));
    roi = r;
  }
  const PsfEstimate e = EstimatePsf(GreyInPhotoUnits(photo), roi);
  nlohmann::json j;
  j["psf"] = {{"model", e.psf.kind == PsfModel::Kind::kGaussian ? "gaussian" : "measured"},
              {"sigma_px", e.psf.sigma_px},
              {"gaussian_sigma_px", e.gaussianSigma_px},
              {"fit_residual_gaussian", e.fitResidualGaussian},
              {"fit_residual_measured", e.fitResidualMeasured}};
  j["noise_sigma"] = e.noiseSigma;
  j["edge_found"] = e.edgeFound;
  if (e.edgeFound) {
    j["edge"] = {{"roi", {e.edgeRoi.x, e.edgeRoi.y, e.edgeRoi.width, e.edgeRoi.height}},
                 {"angle_deg", e.edgeAngle_deg},
                 {"contrast", e.edgeContrast}};
  }
  j["flat_roi"] = {e.flatRoi.x, e.flatRoi.y, e.flatRoi.width, e.flatRoi.height};
  j["bit_depth"] = bits;
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace

void AddPsfCommand(CLI::App& root, Action& action) {
  auto args = std::make_shared<PsfArgs>();
  CLI::App* c =
      root.add_subcommand("psf", "Estimate a photo's blur (PSF, from a straight edge) and noise (from a flat region)");
  c->add_option("--photo", args->photo, "The photo")->required();
  c->add_option("--roi", args->roi, "Measure the edge inside x,y,w,h only")->delimiter(',')->expected(4);
  c->callback([args, &action] { action = [args] { return RunPsf(*args); }; });
}

}  // namespace etalon::app
