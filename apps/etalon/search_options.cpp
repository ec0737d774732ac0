#include "search_options.h"

#include <filesystem>
#include <opencv2/core.hpp>
#include <system_error>

#include "etalon/core/error.h"

namespace etalon::app {

void AddSearchOptions(CLI::App* c, SearchKnobs& k) {
  const std::string g = "Search";
  c->add_option("--threshold", k.threshold, "Detection threshold on the final correlation (default 0.55)")
      ->check(CLI::Range(-1.0, 1.0))
      ->group(g);
  c->add_option("--coarsest-level", k.coarsestLevel, "Coarsest pyramid level (default: automatic)")
      ->check(CLI::Range(0, 5))
      ->group(g);
  c->add_flag("--flat", k.flat, "No pyramid: search at full resolution (slow; the baseline)")->group(g);
  c->add_flag("--no-psf", k.noPsf, "Do not blur references by the photo's PSF (a baseline)")->group(g);
  c->add_option("--final-samples", k.finalSamples,
                "n×n sensor-area samples of the full-resolution references (default 1)")
      ->check(CLI::Range(1, 8))
      ->group(g);
  c->add_option("--max-scale-change", k.scaleChange,
                "Hypothesis cells split until the part's scale varies less than this (default 0.25)")
      ->check(CLI::Range(0.01, 10.0))
      ->group(g);
  c->add_option("--localise-step", k.localiseStep,
                "Azimuth step of the first (localising) coarse pass, degrees (default 90; 0: the azimuth step)")
      ->check(CLI::Range(0.0, 360.0))
      ->group(g);
  c->add_option("--sweep-step", k.sweepStep,
                "Azimuth step of the second coarse pass at the places found, degrees (default 15; 0: the azimuth step)")
      ->check(CLI::Range(0.0, 360.0))
      ->group(g);
  c->add_flag("--no-photometric-fit", k.noPhotometricFit,
              "The climb and the confirmation correlate the references as rendered, without fitting the photo's "
              "sun/sky balance and gains")
      ->group(g);
  c->add_flag("--no-fit-climb", k.noFitClimb,
              "The photometric fit at the full-resolution confirmation only, not in the azimuth climb")
      ->group(g);
  c->add_flag("--no-shape-adaptive", k.noShapeAdaptive,
              "Coarse level by the parts' size and every type in the fixed coarse steps (the search before shape "
              "adaptation)")
      ->group(g);
  c->add_option("--type-prune-margin", k.typePrune,
                "Finer levels keep every type's best candidate within this of the best (default 0.15)")
      ->check(CLI::Range(0.0, 2.0))
      ->group(g);
  c->add_option("--min-feature", k.minFeature,
                "The coarsest level keeps every type's typical feature at least this wide, px (default 2.5)")
      ->check(CLI::Range(0.0, 64.0))
      ->group(g);
  c->add_option("--min-localise-feature", k.minLocaliseFeature,
                "The first (localising) pass's level keeps every type's typical feature at least this wide, px "
                "(default 2.5)")
      ->check(CLI::Range(0.0, 64.0))
      ->group(g);
  c->add_option(
       "--localise-turn", k.localiseTurn,
       "First-pass half step turns a type's farthest feature by at most this × its thickness (default 0: no limit)")
      ->check(CLI::Range(0.0, 100.0))
      ->group(g);
  c->add_option("--sweep-turn", k.sweepTurn,
                "Second-pass half step turns a type's farthest feature by at most this × its thickness (default 0.2)")
      ->check(CLI::Range(0.0, 100.0))
      ->group(g);
  c->add_option("--support-margin", k.supportMargin,
                "Finer levels correlate on object ∪ shadow grown by this many level px (+2σ of the PSF); -1 (the "
                "default): the whole template window")
      ->check(CLI::Range(-1, 64))
      ->group(g);
  c->add_flag("--no-reuse", k.noReuse,
              "Full-resolution confirmation by a plain render instead of the sample-reusing synthesis")
      ->group(g);
  c->add_option("--dump-correlation", k.dumpCorrelation,
                "Write every coarse correlation map (EXR) into this directory (evaluate: one subdirectory per case)")
      ->group(g);
}

RecognizeOptions RecognizeOptionsOf(const SearchKnobs& k) {
  RecognizeOptions opt;
  opt.pyramid = !k.flat;
  opt.psfAdaptation = !k.noPsf;
  opt.reuseSamples = !k.noReuse;
  if (k.threshold >= 0) opt.detectThreshold = k.threshold;
  if (k.coarsestLevel >= 0) opt.coarsestLevel = k.coarsestLevel;
  if (k.finalSamples > 0) opt.finalSamplesPerSide = k.finalSamples;
  if (k.scaleChange > 0) opt.maxScaleChange = k.scaleChange;
  if (k.localiseStep >= 0) opt.localiseStep_deg = k.localiseStep;
  if (k.sweepStep >= 0) opt.sweepStep_deg = k.sweepStep;
  opt.shapeAdaptive = !k.noShapeAdaptive;
  opt.photometricFit = !k.noPhotometricFit;
  opt.photometricFitClimb = !k.noFitClimb;
  if (k.minFeature >= 0) opt.minFeaturePx = k.minFeature;
  if (k.typePrune >= 0) opt.typePruneMargin = k.typePrune;
  if (k.supportMargin >= -1) opt.supportMargin_px = k.supportMargin;
  if (k.minLocaliseFeature >= 0) opt.minLocaliseFeaturePx = k.minLocaliseFeature;
  if (k.localiseTurn >= 0) opt.localiseTurn = k.localiseTurn;
  if (k.sweepTurn >= 0) opt.sweepTurn = k.sweepTurn;
  return opt;
}

void PrepareDumpDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir, "", "cannot create the correlation dump directory: " + ec.message());
}

CLI::Option* AddThreadsOption(CLI::App* c, int& threads, const std::string& description) {
  return c->add_option("--threads", threads, description)->check(CLI::Range(0, 1024));
}

ThreadLimit::ThreadLimit(int threads) {
  if (threads <= 0) return;
  control_ =
      std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  cv::setNumThreads(threads);  // OpenCV's own pool (resize, matchTemplate) alike
}

ThreadLimit::~ThreadLimit() = default;

}  // namespace etalon::app
