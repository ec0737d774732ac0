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
  j["psf"] = {{"model", e.psf.kind == PsfModel::Kind::Gaussian ? "gaussian" : "measured"},
              {"sigma_px", e.psf.sigma_px},
              {"gaussian_sigma_px", e.gaussian_sigma_px},
              {"fit_residual_gaussian", e.fit_residual_gaussian},
              {"fit_residual_measured", e.fit_residual_measured}};
  j["noise_sigma"] = e.noise_sigma;
  j["edge_found"] = e.edge_found;
  if (e.edge_found) {
    j["edge"] = {{"roi", {e.edge_roi.x, e.edge_roi.y, e.edge_roi.width, e.edge_roi.height}},
                 {"angle_deg", e.edge_angle_deg},
                 {"contrast", e.edge_contrast}};
  }
  j["flat_roi"] = {e.flat_roi.x, e.flat_roi.y, e.flat_roi.width, e.flat_roi.height};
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
