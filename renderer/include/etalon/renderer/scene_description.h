// Everything a scene or conditions file says, as values (docs/file-formats.md): what BuildStage turns into
// the stage of a photo and BuildScene into a scene.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "etalon/renderer/atmosphere.h"
#include "etalon/renderer/camera.h"
#include "etalon/renderer/camera_physics.h"
#include "etalon/renderer/clouds.h"
#include "etalon/renderer/lighting.h"
#include "etalon/renderer/scene.h"
#include "etalon/renderer/sun_position.h"

namespace etalon {

// The sun as given in a scene or conditions file (azimuth/elevation, direction, or place + time).
struct SunSpec {
  Vec3 dirToSun{0, 0, 1};
  double azimuth_deg = 0, elevation_deg = 90;
  // How it was given, so that a writer (scene_writer.h) says it the same way: a place + time stays a place
  // + time. kAngles: azimuth_deg, elevation_deg as given; kDirection: `direction` as given (dirToSun is it
  // normalised); kPlaceTime: `observer` and `time`.
  enum class Form : std::uint8_t { kAngles, kDirection, kPlaceTime };
  Form form = Form::kAngles;
  Vec3 direction{0, 0, 1};
  SunObserver observer;  // latitude_deg, longitude_deg, elevation_m, pressure_hpa, temperature_c
  std::string time;      // ISO 8601 with its UTC offset, as given
};

// The sun in each form, computed exactly as the parser computes it (so a description built in code reads
// back equal from its file). Direction: a non-zero finite vector towards the sun. Place + time throws
// InputError("", "<prefix>latitude_deg" / "<prefix>time" ..., problem) for an invalid observer or time.
SunSpec SunFromAngles(double azimuth_deg, double elevation_deg);
SunSpec SunFromDirection(const Vec3& towardsSun);
SunSpec SunFromPlaceAndTime(const SunObserver& observer, const std::string& time, const std::string& prefix = "");

// A model placed in a scene: rotated by azimuth_deg about +Z (counter-clockwise seen from above), then
// moved to `position`.
struct PlacedModel {
  std::shared_ptr<const Model> model;
  Vec3 position{0.0};
  double azimuth_deg = 0;
};

// Everything a scene file says, before it is built (BuildStage, BuildScene). Conditions files for `recognize`
// are scene files with extra keys (ParseSceneDescription's `extraKeys`).
struct SceneDescription {
  std::string file;
  CameraSpec camera;
  std::optional<SunSpec> sun;
  std::optional<double> diffuseRatio;  // sky.diffuse_ratio; absent: computed from atmosphere + sun
  double tau0 = 0.3;                   // atmosphere.tau0
  // Physics extensions (docs/physics.md, docs/file-formats.md); each is off when its key is absent.
  std::optional<int> cieSkyType;          // sky.distribution: a CIE standard general sky type 1…15; absent: uniform
  std::optional<double> skyTemperatureK;  // sky.color_temperature_k (spectral: 12000 K by default)
  double cloudCover = 0;                  // sky.cloud_cover, 0…1
  bool spectral = false;                  // atmosphere.spectral: Planck colours and τ(λ) attenuation of the sun
  double sunTemperatureK = kSunTemperatureK;  // atmosphere.sun_temperature_k
  ClearSkyOptions clearSky;                   // atmosphere.pressure_hpa, ozone_cm, water_cm
  std::optional<Rgb> extinctionPerKm;         // atmosphere.extinction_per_km (or 3.912 / visibility_km)
  std::optional<Rgb> airlight;                // atmosphere.airlight; absent: the horizon sky radiance
  double lengthUnit_m = 1;                    // atmosphere.length_unit_m: metres per scene unit
  bool groundReflection = false;              // ground.reflected_light
  std::optional<CameraOptics> optics;         // camera.optics
  std::optional<Ground> ground = Ground{};
  std::vector<PointLight> lights;
  RenderSettings settings;
  std::vector<Cloud> clouds;  // "clouds" (§6.5.2)
  std::vector<PlacedModel> objects;
};

}  // namespace etalon
