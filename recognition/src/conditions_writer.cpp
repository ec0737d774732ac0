// Conditions → conditions file JSON: the scene writer plus the keys ParseConditions (conditions.cpp) reads.
#include "etalon/recognition/conditions_writer.h"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <filesystem>

#include "etalon/core/atomic_file.h"
#include "etalon/core/error.h"
#include "etalon/core/json_interop.h"

namespace etalon {

std::string ConditionsToJson(const Conditions& c, const SceneWriteOptions& options) {
  const SearchSpec dflt;
  const SearchSpec& s = c.search;
  ETALON_CHECK(s.fullCircle == (s.azimuthTo_deg - s.azimuthFrom_deg >= 360),
               fmt::format("SearchSpec::fullCircle ({}) contradicts the range [{}, {}]", s.fullCircle,
                           s.azimuthFrom_deg, s.azimuthTo_deg));
  nlohmann::json search = nlohmann::json::object();
  if (s.azimuthStep_deg != dflt.azimuthStep_deg) search["azimuth_step_deg"] = s.azimuthStep_deg;
  auto same = [](double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); };
  if (!same(s.azimuthFrom_deg, dflt.azimuthFrom_deg) || !same(s.azimuthTo_deg, dflt.azimuthTo_deg))
    search["azimuth_range_deg"] = {s.azimuthFrom_deg, s.azimuthTo_deg};
  if (s.region) search["region"] = {s.region->x, s.region->y, s.region->width, s.region->height};
  if (s.maxInstances != dflt.maxInstances) search["max_instances"] = s.maxInstances;
  if (s.carryFixedContent) search["fixed_content"] = "carried";

  SceneWriteOptions o = options;
  if (!search.empty()) o.extraMembers.emplace_back("search", search.dump());
  if (c.psfSigma_px) o.extraMembers.emplace_back("psf", nlohmann::json{{"sigma_px", *c.psfSigma_px}}.dump());
  if (c.uncertainty)
    o.extraMembers.emplace_back("uncertainty", nlohmann::json{{"camera_position_m", c.uncertainty->cameraPosition_m},
                                                              {"camera_angle_deg", c.uncertainty->cameraAngle_deg},
                                                              {"focal_rel", c.uncertainty->focalRel},
                                                              {"sun_angle_deg", c.uncertainty->sunAngle_deg}}
                                                   .dump());
  switch (c.response.kind) {
    case CameraResponse::Kind::kAuto:
      break;
    case CameraResponse::Kind::kSrgb:
      o.extraMembers.emplace_back("camera_response", "\"srgb\"");
      break;
    case CameraResponse::Kind::kLinear:
      o.extraMembers.emplace_back("camera_response", "\"linear\"");
      break;
    case CameraResponse::Kind::kGamma:
      o.extraMembers.emplace_back("camera_response", nlohmann::json{{"gamma", c.response.gamma}}.dump());
      break;
  }
  return SceneDescriptionToJson(c.scene, o);
}

void WriteConditions(const std::string& path, const Conditions& c, SceneWriteOptions options) {
  options.directory = std::filesystem::absolute(path).parent_path().string();
  WriteFileAtomically(path, ConditionsToJson(c, options));
}

}  // namespace etalon
