// Model and scene files (../shared/contract.md, docs/file-formats.md): JSON → Model / Scene.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "etalon/core/json_reader.h"
#include "etalon/renderer/atmosphere.h"
#include "etalon/renderer/camera_physics.h"
#include "etalon/renderer/scene.h"

namespace etalon {

// Parses a model object (`{"name", "symmetry_deg", "material", "csg"}`).
Model ParseModel(const JsonReader& j);
Model LoadModel(const std::string& file);

// A material object; `base` supplies the keys that are absent (inheritance down the CSG tree). `texture`
// receives its "texture" (left as is when absent: inherited); null: a "texture" key is an error.
Material ParseMaterial(const JsonReader& j, const Material& base, std::shared_ptr<const Texture>* texture = nullptr);

// A "texture" object (texture.h, docs/textures.md). `ground`: the ground's (world X/Y, optional "georef");
// `base`: the albedo of the material it textures (the default of "albedo" and "outside_albedo"). Image
// files are resolved relative to the JSON file's directory and loaded here, once.
std::shared_ptr<const Texture> ParseTexture(const JsonReader& j, bool ground, const Rgb& base);

// The sun as given in a scene or conditions file (azimuth/elevation, direction, or place + time).
struct SunSpec {
  Vec3 dirToSun{0, 0, 1};
  double azimuth_deg = 0, elevation_deg = 90;
};
std::optional<SunSpec> ParseSun(const JsonReader& j);

struct PlacedModel {
  std::shared_ptr<const Model> model;
  Vec3 position{0.0};
  double azimuth_deg = 0;
};

// Everything a scene file says, before the objects are baked into a Scene. Conditions files for
// `recognize` are scene files without objects; they reuse this with `allowExtra` keys.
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

// `extraKeys`: additional top-level keys the caller handles itself (e.g. "search", "psf").
SceneDescription ParseSceneDescription(const JsonReader& j, std::initializer_list<const char*> extraKeys = {},
                                       bool allowObjects = true);
SceneDescription LoadSceneDescription(const std::string& file);

// The lighting a description implies: sun irradiance 1 (relative units) normal to the beam, the uniform
// sky from diffuse_ratio (or from τ₀ and the sun elevation), and the point sources.
Lighting MakeLighting(const SceneDescription& d);

// EstimateDiffuseRatio (the Bird & Hulstrom clear sky used when sky.diffuse_ratio is absent) and
// KastenYoungAirMass are declared in atmosphere.h.

// Builds the scene: camera, lighting, ground, and the objects placed.
Scene BuildScene(const SceneDescription& d);

}  // namespace etalon
