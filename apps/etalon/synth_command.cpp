// `etalon synth --out DIR [--count N] [--object-free M] [--seed S] [--width W --height H] [--models M.json ...]`:
// writes a seeded set of synthetic conveyor photos with their conditions and ground truth (docs/datasets.md);
// `--scenes` several parts and distractors per photo.
#include <fmt/format.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "etalon/core/error.h"
#include "etalon/datasets_synth/synth.h"
#include "flag_values.h"
#include "progress.h"
#include "search_options.h"

namespace etalon::app {
namespace {

// Flags are taken as text and converted here, so a malformed value is an InputError naming the flag (exit 2).
struct SynthArgs {
  std::string out, count, objectFree, seed, width, height, supersample, threads, psfSigma, noise, placeTime,
      sunElevation, tiltMax;
  std::vector<std::string> models;
  std::string randomBank, bankSeed;
  bool thinParts = false;
  bool povray = false;
  bool cycles = false;
  std::string cyclesSamples;
  bool scenes = false;
  std::string parts, distractors, uncertainty, jpegFraction, distortionFraction;
  bool quiet = false;
};

template <class T>
T ParseInteger(const std::string& text, const std::string& flag) {
  T value{};
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto r = std::from_chars(begin, end, value);
  if (text.empty() || r.ec != std::errc() || r.ptr != end)
    throw InputError("", flag, fmt::format("expected an integer, got \"{}\"", text));
  return value;
}

// "a,b" (or one value a: the range [a, a]), each value read by parse(text, flag).
template <class T, class Parse>
void ParseRange(const std::string& text, const std::string& flag, T& lo, T& hi, Parse parse) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos) {
    lo = hi = parse(text, flag);
    return;
  }
  lo = parse(text.substr(0, comma), flag);
  hi = parse(text.substr(comma + 1), flag);
}

// "CAM_POS_M,CAM_ANGLE_DEG,FOCAL_REL,SUN_DEG": exactly four numbers.
CaptureUncertainty ParseUncertainty(const std::string& text) {
  std::vector<double> v;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    v.push_back(ParseNumber(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start),
                            "--uncertainty"));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (v.size() != 4)
    throw InputError("", "--uncertainty",
                     fmt::format("expected 4 numbers CAM_POS_M,CAM_ANGLE_DEG,FOCAL_REL,SUN_DEG, got {}", v.size()));
  return {v[0], v[1], v[2], v[3]};
}

// The library names its options like the JSON index ("count", "psf_sigma_min", ...): name the flags instead.
const std::map<std::string, std::string>& FlagNames() {
  static const std::map<std::string, std::string> names = {{"count", "--count"},
                                                           {"object_free", "--object-free"},
                                                           {"width", "--width"},
                                                           {"height", "--height"},
                                                           {"supersample", "--supersample"},
                                                           {"threads", "--threads"},
                                                           {"psf_sigma_min", "--psf-sigma"},
                                                           {"psf_sigma_max", "--psf-sigma"},
                                                           {"noise_min", "--noise"},
                                                           {"noise_max", "--noise"},
                                                           {"place_time_sun_fraction", "--place-time-fraction"},
                                                           {"sun_elevation_min_deg", "--sun-elevation"},
                                                           {"sun_elevation_max_deg", "--sun-elevation"},
                                                           {"tilt_max_deg", "--tilt-max"},
                                                           {"povray", "--povray"},
                                                           {"cycles", "--cycles"},
                                                           {"cycles_samples", "--cycles-samples"},
                                                           {"parts_min", "--parts"},
                                                           {"parts_max", "--parts"},
                                                           {"distractors_min", "--distractors"},
                                                           {"distractors_max", "--distractors"},
                                                           {"uncertainty", "--uncertainty"},
                                                           {"jpeg_fraction", "--jpeg-fraction"},
                                                           {"distortion_fraction", "--distortion-fraction"}};
  return names;
}

// --random-bank N [--bank-seed S] [--thin-parts]: the bank to generate, if any.
std::optional<RandomBankOptions> RandomBankOf(const SynthArgs& a) {
  if (a.randomBank.empty()) {
    if (!a.bankSeed.empty()) throw InputError("", "--bank-seed", "needs --random-bank N");
    if (a.thinParts) throw InputError("", "--thin-parts", "needs --random-bank N");
    return std::nullopt;
  }
  if (!a.models.empty())
    throw InputError("", "--random-bank", "cannot be combined with --models (the generated parts are the set's bank)");
  RandomBankOptions bank;
  bank.count = ParseInteger<int>(a.randomBank, "--random-bank");
  if (!a.bankSeed.empty()) bank.seed = ParseInteger<std::uint64_t>(a.bankSeed, "--bank-seed");
  bank.thinParts = a.thinParts;
  try {
    ValidateRandomBankOptions(bank);
  } catch (const InputError& e) {
    throw InputError("", "--random-bank", e.problem());
  }
  return bank;
}

int RunSynth(const SynthArgs& a) {
  if (a.out.empty()) throw InputError("", "--out", "is required");
  SynthOptions o;
  if (!a.count.empty()) o.count = ParseInteger<int>(a.count, "--count");
  // Without --object-free, a quarter of --count (rounded; the default 200 gives the old default 50).
  if (!a.objectFree.empty())
    o.objectFree = ParseInteger<int>(a.objectFree, "--object-free");
  else if (!a.count.empty() && o.count >= 0)
    o.objectFree = (o.count + 2) / 4;
  if (!a.seed.empty()) o.seed = ParseInteger<std::uint64_t>(a.seed, "--seed");
  if (!a.width.empty()) o.width = ParseInteger<int>(a.width, "--width");
  if (!a.height.empty()) o.height = ParseInteger<int>(a.height, "--height");
  if (!a.supersample.empty()) o.supersample = ParseInteger<int>(a.supersample, "--supersample");
  if (!a.threads.empty()) o.threads = ParseInteger<int>(a.threads, "--threads");
  if (!a.psfSigma.empty()) ParseRange(a.psfSigma, "--psf-sigma", o.psfSigmaMin, o.psfSigmaMax, ParseNumber);
  if (!a.noise.empty()) ParseRange(a.noise, "--noise", o.noiseMin, o.noiseMax, ParseNumber);
  if (!a.sunElevation.empty())
    ParseRange(a.sunElevation, "--sun-elevation", o.sunElevationMin_deg, o.sunElevationMax_deg, ParseNumber);
  if (!a.tiltMax.empty()) o.tiltMax_deg = ParseNumber(a.tiltMax, "--tilt-max");
  if (!a.placeTime.empty()) o.placeTimeSunFraction = ParseNumber(a.placeTime, "--place-time-fraction");
  o.modelFiles = a.models;
  o.randomBank = RandomBankOf(a);
  o.povray = a.povray;
  o.cycles = a.cycles;
  if (!a.cyclesSamples.empty()) o.cyclesSamples = ParseInteger<int>(a.cyclesSamples, "--cycles-samples");
  o.scenes = a.scenes;
  for (const auto& [text, flag] : {std::pair{&a.parts, "--parts"}, std::pair{&a.distractors, "--distractors"}})
    if (!text->empty() && !a.scenes) throw InputError("", flag, "needs --scenes");
  if (!a.parts.empty()) ParseRange(a.parts, "--parts", o.partsMin, o.partsMax, ParseInteger<int>);
  if (!a.distractors.empty())
    ParseRange(a.distractors, "--distractors", o.distractorsMin, o.distractorsMax, ParseInteger<int>);
  if (!a.uncertainty.empty()) o.uncertainty = ParseUncertainty(a.uncertainty);
  if (!a.jpegFraction.empty()) o.jpegFraction = ParseNumber(a.jpegFraction, "--jpeg-fraction");
  if (!a.distortionFraction.empty()) o.distortionFraction = ParseNumber(a.distortionFraction, "--distortion-fraction");
  try {
    ValidateSynthOptions(o);
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    const auto it = FlagNames().find(e.jsonPath());
    throw InputError("", it != FlagNames().end() ? it->second : e.jsonPath(), e.problem());
  }
  if (CaseCount(o) == 0) throw InputError("", "--count", "nothing to generate (--count and --object-free are both 0)");
  std::error_code ec;
  if (std::filesystem::exists(a.out, ec) && !std::filesystem::is_directory(a.out, ec))
    throw InputError(a.out, "", "--out must be a directory, and this is a file");

  const ThreadLimit threadLimit(o.threads);
  const auto t0 = std::chrono::steady_clock::now();
  std::string bankLine;
  if (o.randomBank) {
    const std::string dir = (std::filesystem::path(a.out) / "models").string();
    o.modelFiles = WriteRandomBank(*o.randomBank, dir);
    bankLine = fmt::format("random bank of {} parts (bank seed {}{}) in {}, generated in {:.2f} s\n",
                           o.randomBank->count, o.randomBank->seed, o.randomBank->thinParts ? ", thin parts" : "", dir,
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  Progress::Options po;
  po.mode = Progress::ModeFor(a.quiet);
  po.every = 25;
  Progress progress("synth", static_cast<size_t>(CaseCount(o)), po);
  const nlohmann::json index = WriteSet(o, a.out, [&] { progress.Step(); });
  progress.Finish();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!a.quiet) {
    std::cout << bankLine;
    const int n = CaseCount(o);
    std::cout << fmt::format(
        "wrote {} cases ({} {}, {} {}, {}x{}, seed {}) to {} in {:.1f} s "
        "({:.2f} cases/s); index {}\n",
        n, o.count, o.scenes ? "scenes" : "with a part", o.objectFree,
        o.scenes ? "with distractors only" : "object-free", o.width, o.height, o.seed, a.out, s, n / std::max(s, 1e-9),
        (std::filesystem::path(a.out) / "index.json").string());
  }
  return 0;
}

}  // namespace

void AddSynthCommand(CLI::App& root, Action& action) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* c = root.add_subcommand(
      "synth",
      "Writes a seeded set of synthetic conveyor photos with ground truth: for each case DIR/<id>.png (8-bit sRGB),\n"
      "DIR/<id>.conditions.json (for `etalon recognize`) and DIR/<id>.truth.json, plus DIR/index.json.\n"
      "The same seed gives the same bytes on any number of threads (docs/datasets.md).");
  c->add_option("--out", args->out, "Output directory (required; created when missing; existing cases are overwritten)")
      ->type_name("DIR");
  c->add_option("--count", args->count, "Cases with one part (default 200)")->type_name("N");
  c->add_option("--object-free", args->objectFree,
                "Cases with the belt only (default: a quarter of --count, rounded; 50 for the default 200)")
      ->type_name("M");
  c->add_option("--seed", args->seed, "Seed, an unsigned 64-bit integer (default 1)")->type_name("S");
  c->add_option("--width", args->width, "Image width, px (default 640)")->type_name("W");
  c->add_option("--height", args->height, "Image height, px (default 480)")->type_name("H");
  c->add_option("--models", args->models, "Model files of the bank (default: every models/parts/*.json)")
      ->type_name("M.json");
  c->add_option("--random-bank", args->randomBank,
                "Generate a bank of N random parts (T, L, U, H, frames, rods, plates, crosses, stars, forks, ...)\n"
                "into DIR/models/<name>.json and use it as the bank (not with --models)")
      ->type_name("N");
  c->add_option("--bank-seed", args->bankSeed, "Seed of the random bank, an unsigned 64-bit integer (default 1)")
      ->type_name("S");
  c->add_flag("--thin-parts", args->thinParts,
              "The random bank is a thin-part stress bank: bars and arms of width 1/10 to 1/5 of their length");
  c->add_option("--supersample", args->supersample, "n: n×n sensor-area samples per pixel (default 3)")->type_name("N");
  c->add_option("--psf-sigma", args->psfSigma, "Range of the Gaussian PSF sigma, px (default 0.5,3)")
      ->type_name("MIN,MAX");
  c->add_option("--noise", args->noise, "Range of the read-noise sigma, 8-bit units (default 0.5,3)")
      ->type_name("MIN,MAX");
  c->add_option("--sun-elevation", args->sunElevation, "Range of the sun's elevation, degrees (default 15,75)")
      ->type_name("MIN,MAX");
  c->add_option("--tilt-max", args->tiltMax,
                "The camera's optical axis is off vertical by up to this, degrees (uniform; default 60)")
      ->type_name("DEG");
  c->add_option("--place-time-fraction", args->placeTime,
                "Fraction of cases whose sun is given as place + time (default 0.5)")
      ->type_name("F");
  c->add_option("--threads", args->threads, "Worker threads (0: all cores); the output is identical for any count")
      ->type_name("N");
  c->add_flag("--povray", args->povray,
              "Render the photos with POV-Ray 3.7 (radiosity, sky_sphere, the sun as a parallel light) instead of\n"
              "etalon; the same scenes, conditions, truth and photo chain (needs povray; slow)");
  c->add_flag("--cycles", args->cycles,
              "Render the photos with Blender Cycles (path traced: Principled BSDF materials, Nishita sky, a sun\n"
              "lamp of 0.53 deg; exposure metered from the frame) instead of etalon; the same scenes, conditions,\n"
              "truth and photo chain (needs blender; slow)");
  c->add_option("--cycles-samples", args->cyclesSamples, "Cycles paths per pixel (default 64)")->type_name("N");
  c->add_flag("--scenes", args->scenes,
              "Scenes: each part case holds several parts of the bank (some touching or hiding each other) and\n"
              "objects that are not in the bank on a textured belt; the object-free cases hold such objects only");
  c->add_option("--parts", args->parts, "Scenes: range of the number of bank parts per case (default 2,4)")
      ->type_name("MIN,MAX");
  c->add_option("--distractors", args->distractors,
                "Scenes: range of the number of objects not in the bank per case (default 0,3; at least 1 in a\n"
                "case without parts)")
      ->type_name("MIN,MAX");
  c->add_option("--uncertainty", args->uncertainty,
                "The conditions files state the camera and sun with Gaussian errors of these one-sigma sizes\n"
                "(camera position m, camera angle deg, relative focal length, sun angle deg; the photos are\n"
                "rendered with the true ones), and say them in \"uncertainty\" (default: exact)")
      ->type_name("CAM_POS_M,CAM_ANGLE_DEG,FOCAL_REL,SUN_DEG");
  c->add_option("--jpeg-fraction", args->jpegFraction,
                "Share of photos written as JPEG (<id>.jpg, quality 80-95) instead of PNG (default 0)")
      ->type_name("F");
  c->add_option("--distortion-fraction", args->distortionFraction,
                "Share of cases whose camera has lens distortion (camera.distortion k1, k2, p1, p2; default 0)")
      ->type_name("F");
  c->add_flag("-q,--quiet", args->quiet, "Print nothing on success (no progress either)");
  c->callback([args, &action] { action = [args] { return RunSynth(*args); }; });
}

}  // namespace etalon::app
