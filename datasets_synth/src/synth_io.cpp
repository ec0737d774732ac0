// Writing cases and sets: every file appears atomically (temporary beside it, then rename).
#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <filesystem>

#include "etalon/core/atomic_file.h"
#include "etalon/core/error.h"
#include "etalon/core/image_io.h"
#include "etalon/datasets_synth/synth.h"

namespace etalon {

void WriteJsonAtomic(const std::string& path, const nlohmann::json& j) { WriteFileAtomically(path, j.dump(2) + "\n"); }

void WriteCase(const SynthCase& c, const std::string& dir) {
  const std::filesystem::path d(dir);
  // The photo last: a complete photo implies its JSON files are complete too.
  WriteFileAtomically((d / (c.id + ".conditions.json")).string(), c.conditionsJson);
  WriteJsonAtomic((d / (c.id + ".truth.json")).string(), c.truth);
  ImageWriteOptions image;
  if (c.jpegQuality > 0) image.jpegQuality = c.jpegQuality;
  WriteImage((d / c.photoFile).string(), c.photo, image);
}

namespace {

nlohmann::json OptionsJson(const SynthOptions& o, std::uint64_t distractorBankSeed) {
  nlohmann::json j = {{"seed", o.seed},
                      {"count", o.count},
                      {"object_free", o.objectFree},
                      {"width", o.width},
                      {"height", o.height},
                      {"distance_m", {o.distanceMin_m, o.distanceMax_m}},
                      {"tilt_max_deg", o.tiltMax_deg},
                      {"horizon_margin_deg", o.horizonMargin_deg},
                      {"span_px_at_640x480", {o.spanMin_px, o.spanMax_px}},
                      {"belt_offset_max_m", o.beltOffsetMax_m},
                      {"margin_fraction", o.marginFraction},
                      {"shadow_inside_min", o.shadowInsideMin},
                      {"sun_elevation_deg", {o.sunElevationMin_deg, o.sunElevationMax_deg}},
                      {"place_time_sun_fraction", o.placeTimeSunFraction},
                      {"diffuse_ratio", {o.diffuseRatioMin, o.diffuseRatioMax}},
                      {"tau0", {o.tau0Min, o.tau0Max}},
                      {"ground_albedo", {o.groundAlbedoMin, o.groundAlbedoMax}},
                      {"supersample", o.supersample},
                      {"povray", o.povray},
                      {"psf_sigma_px", {o.psfSigmaMin, o.psfSigmaMax}},
                      {"noise_sigma", {o.noiseMin, o.noiseMax}},
                      {"white_level", o.whiteLevel},
                      {"exposure_jitter", o.exposureJitter},
                      {"search_azimuth_step_deg", o.searchAzimuthStep_deg}};
  if (o.randomBank)
    j["random_bank"] = {
        {"count", o.randomBank->count}, {"seed", o.randomBank->seed}, {"thin_parts", o.randomBank->thinParts}};
  if (o.scenes)
    j["scenes"] = {{"parts", {o.partsMin, o.partsMax}},
                   {"distractors", {o.distractorsMin, o.distractorsMax}},
                   {"distractor_bank_seed", distractorBankSeed},
                   {"close_fraction", o.closeFraction},
                   {"visible_min", o.visibleMin},
                   {"max_instances", o.sceneMaxInstances}};
  if (o.uncertainty)
    j["uncertainty"] = {{"camera_position_m", o.uncertainty->cameraPosition_m},
                        {"camera_angle_deg", o.uncertainty->cameraAngle_deg},
                        {"focal_rel", o.uncertainty->focalRel},
                        {"sun_angle_deg", o.uncertainty->sunAngle_deg}};
  j["jpeg_fraction"] = o.jpegFraction;
  j["distortion_fraction"] = o.distortionFraction;
  return j;
}

}  // namespace

nlohmann::json WriteSet(const SynthOptions& options, const std::string& dir, const std::function<void()>& caseWritten) {
  PrepareOutputDirectory(dir);
  SynthOptions inner = options;
  inner.threads = 0;  // the renders join the set's arena
  inner.keepClean = false;
  const SynthGenerator gen(inner);
  const int n = CaseCount(options);
  std::vector<nlohmann::json> entries(static_cast<size_t>(n));
  auto run = [&] {
    tbb::parallel_for(0, n, [&](int i) {
      const SynthCase c = gen.Generate(i);
      WriteCase(c, dir);
      entries[static_cast<size_t>(i)] = {
          {"id", c.id},           {"object_free", c.truth["object_free"]},   {"type", c.truth["type"]},
          {"photo", c.photoFile}, {"conditions", c.id + ".conditions.json"}, {"truth", c.id + ".truth.json"}};
      if (caseWritten) caseWritten();
    });
  };
  if (options.threads > 0)
    tbb::task_arena(options.threads).execute(run);
  else
    run();
  nlohmann::json index = {{"generator", "etalon synth"},
                          {"options", OptionsJson(options, gen.distractorBankSeed())},
                          {"models", gen.modelFiles()},
                          {"cases", entries}};
  WriteJsonAtomic((std::filesystem::path(dir) / "index.json").string(), index);
  return index;
}

}  // namespace etalon
