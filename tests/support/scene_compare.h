// Field-by-field comparison of scene descriptions for the writers' round-trip tests: doubles
// compare bit for bit, models and textures by their compiled values and their kept source. Returns the
// names of the fields that differ (empty: equal). SceneDescription::file (where it was read from) is not
// compared; a texture image's file name compares as the file it names.
#pragma once

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "etalon/renderer/scene_description.h"
#include "etalon/renderer/texture.h"

namespace etalon::test {

class Differences {
 public:
  std::vector<std::string> list;

  void Num(const std::string& name, double a, double b) {
    if (std::bit_cast<std::uint64_t>(a) != std::bit_cast<std::uint64_t>(b))
      list.push_back(fmt::format("{}: {:.17g} != {:.17g}", name, a, b));
  }
  void Int(const std::string& name, long long a, long long b) {
    if (a != b) list.push_back(fmt::format("{}: {} != {}", name, a, b));
  }
  void Str(const std::string& name, const std::string& a, const std::string& b) {
    if (a != b) list.push_back(fmt::format("{}: \"{}\" != \"{}\"", name, a, b));
  }
  void Vec(const std::string& name, const Vec3& a, const Vec3& b) {
    for (int c = 0; c < 3; ++c) Num(fmt::format("{}[{}]", name, c), a[c], b[c]);
  }
  void Mat(const std::string& name, const Mat3& a, const Mat3& b) {
    for (int c = 0; c < 3; ++c) Vec(fmt::format("{}[{}]", name, c), a[c], b[c]);
  }
  // Both present or both absent; true when both are present (compare the values then).
  template <class T>
  bool Both(const std::string& name, const T& a, const T& b) {
    if (bool(a) != bool(b))
      list.push_back(fmt::format("{}: {} != {}", name, a ? "set" : "absent", b ? "set" : "absent"));
    return a && b;
  }
  void Bounds(const std::string& name, const Bounds3& a, const Bounds3& b) {
    Vec(name + ".lo", a.lo, b.lo);
    Vec(name + ".hi", a.hi, b.hi);
  }

  void Material(const std::string& n, const etalon::Material& a, const etalon::Material& b) {
    Vec(n + ".albedo", a.albedo, b.albedo);
    Num(n + ".specular", a.specular, b.specular);
    Num(n + ".shininess", a.shininess, b.shininess);
    Num(n + ".retro", a.retro, b.retro);
    Num(n + ".retroExponent", a.retroExponent, b.retroExponent);
    Num(n + ".mirror", a.mirror, b.mirror);
    Num(n + ".transparency", a.transparency, b.transparency);
    Num(n + ".ior", a.ior, b.ior);
    Vec(n + ".absorption", a.absorption, b.absorption);
    Int(n + ".fresnel", int(a.fresnel), int(b.fresnel));
  }

  void Field(const std::string& n, const TextureField& a, const TextureField& b) {
    Int(n + ".kind", int(a.kind), int(b.kind));
    Vec(n + ".row0", a.row0, b.row0);
    Vec(n + ".row1", a.row1, b.row1);
    Vec(n + ".a1", a.a1, b.a1);
    Vec(n + ".a2", a.a2, b.a2);
    if (Both(n + ".image", a.image, b.image)) {
      namespace fs = std::filesystem;
      Str(n + ".image.file", fs::weakly_canonical(a.image->file).string(),
          fs::weakly_canonical(b.image->file).string());
      const cv::Mat &x = a.image->rgb, &y = b.image->rgb;
      if (x.size() != y.size() || x.type() != y.type() || cv::norm(x, y, cv::NORM_INF) != 0)
        list.push_back(n + ".image.rgb: the pixels differ");
    }
    Int(n + ".wrap", int(a.wrap), int(b.wrap));
    Vec(n + ".outside", a.outside, b.outside);
    Int(n + ".seed", a.seed, b.seed);
    Int(n + ".octaves", a.octaves, b.octaves);
    Num(n + ".gain", a.gain, b.gain);
  }

  void Texture(const std::string& n, const etalon::Texture& a, const etalon::Texture& b) {
    Int(n + ".mapping", int(a.mapping), int(b.mapping));
    Mat(n + ".toTexture.L", a.toTexture.L, b.toTexture.L);
    Vec(n + ".toTexture.t", a.toTexture.t, b.toTexture.t);
    Mat(n + ".normalToTexture", a.normalToTexture, b.normalToTexture);
    Mat(n + ".normalFromTexture", a.normalFromTexture, b.normalFromTexture);
    Num(n + ".radius", a.radius, b.radius);
    Num(n + ".sinHalfAngle", a.sinHalfAngle, b.sinHalfAngle);
    if (Both(n + ".albedo", a.albedo, b.albedo)) Field(n + ".albedo", *a.albedo, *b.albedo);
    if (Both(n + ".bump", a.bump, b.bump)) Field(n + ".bump", *a.bump, *b.bump);
    Num(n + ".bumpHeight", a.bumpHeight, b.bumpHeight);
    Vec(n + ".mean", a.mean, b.mean);
    Str(n + ".source", a.source, b.source);
  }

  void Model(const std::string& n, const etalon::Model& a, const etalon::Model& b) {
    Str(n + ".name", a.name, b.name);
    Num(n + ".symmetry_deg", a.symmetry_deg, b.symmetry_deg);
    Str(n + ".file", a.file, b.file);
    Str(n + ".source", a.source, b.source);
    Int(n + ".primitives.size", a.primitives.size(), b.primitives.size());
    for (size_t i = 0; i < std::min(a.primitives.size(), b.primitives.size()); ++i) {
      const Primitive &p = a.primitives[i], &q = b.primitives[i];
      const std::string m = fmt::format("{}.primitives[{}]", n, i);
      Int(m + ".kind", int(p.kind), int(q.kind));
      Int(m + ".planes.size", p.planes.size(), q.planes.size());
      for (size_t k = 0; k < std::min(p.planes.size(), q.planes.size()); ++k) {
        Vec(fmt::format("{}.planes[{}].n", m, k), p.planes[k].n, q.planes[k].n);
        Num(fmt::format("{}.planes[{}].d", m, k), p.planes[k].d, q.planes[k].d);
      }
      Bounds(m + ".bounds", p.bounds, q.bounds);
      Int(m + ".material", p.material, q.material);
    }
    Int(n + ".materials.size", a.materials.size(), b.materials.size());
    for (size_t i = 0; i < std::min(a.materials.size(), b.materials.size()); ++i)
      Material(fmt::format("{}.materials[{}]", n, i), a.materials[i], b.materials[i]);
    Int(n + ".textures.size", a.textures.size(), b.textures.size());
    for (size_t i = 0; i < std::min(a.textures.size(), b.textures.size()); ++i) {
      const std::string t = fmt::format("{}.textures[{}]", n, i);
      if (Both(t, a.textures[i], b.textures[i])) Texture(t, *a.textures[i], *b.textures[i]);
    }
    Int(n + ".nodes.size", a.nodes.size(), b.nodes.size());
    for (size_t i = 0; i < std::min(a.nodes.size(), b.nodes.size()); ++i) {
      const std::string m = fmt::format("{}.nodes[{}]", n, i);
      Int(m + ".op", int(a.nodes[i].op), int(b.nodes[i].op));
      Int(m + ".prim", a.nodes[i].prim, b.nodes[i].prim);
      if (a.nodes[i].children != b.nodes[i].children) list.push_back(m + ".children differ");
    }
    Int(n + ".root", a.root, b.root);
    Bounds(n + ".bounds", a.bounds, b.bounds);
  }

  void Scene(const SceneDescription& a, const SceneDescription& b) {
    const CameraSpec &c = a.camera, &e = b.camera;
    Int("camera.model", int(c.model), int(e.model));
    Num("camera.viewWidth_m", c.viewWidth_m, e.viewWidth_m);
    Num("camera.lineSpacing_m", c.lineSpacing_m, e.lineSpacing_m);
    Vec("camera.position", c.position, e.position);
    Vec("camera.lookAt", c.lookAt, e.lookAt);
    Vec("camera.up", c.up, e.up);
    Int("camera.width", c.width, e.width);
    Int("camera.height", c.height, e.height);
    Num("camera.focalLength_mm", c.focalLength_mm, e.focalLength_mm);
    Num("camera.pixelPitch_um", c.pixelPitch_um, e.pixelPitch_um);
    if (Both("camera.hfov_deg", c.hfov_deg, e.hfov_deg)) Num("camera.hfov_deg", *c.hfov_deg, *e.hfov_deg);
    if (Both("camera.distortion", c.distortion, e.distortion)) {
      Num("camera.distortion.k1", c.distortion->k1, e.distortion->k1);
      Num("camera.distortion.k2", c.distortion->k2, e.distortion->k2);
      Num("camera.distortion.p1", c.distortion->p1, e.distortion->p1);
      Num("camera.distortion.p2", c.distortion->p2, e.distortion->p2);
      Num("camera.distortion.k3", c.distortion->k3, e.distortion->k3);
    }
    if (Both("sun", a.sun, b.sun)) {
      const SunSpec &s = *a.sun, &t = *b.sun;
      Vec("sun.dirToSun", s.dirToSun, t.dirToSun);
      Num("sun.azimuth_deg", s.azimuth_deg, t.azimuth_deg);
      Num("sun.elevation_deg", s.elevation_deg, t.elevation_deg);
      Int("sun.form", int(s.form), int(t.form));
      Vec("sun.direction", s.direction, t.direction);
      Num("sun.observer.latitude_deg", s.observer.latitude_deg, t.observer.latitude_deg);
      Num("sun.observer.longitude_deg", s.observer.longitude_deg, t.observer.longitude_deg);
      Num("sun.observer.elevation_m", s.observer.elevation_m, t.observer.elevation_m);
      Num("sun.observer.pressure_hpa", s.observer.pressure_hpa, t.observer.pressure_hpa);
      Num("sun.observer.temperature_c", s.observer.temperature_c, t.observer.temperature_c);
      Str("sun.time", s.time, t.time);
    }
    if (Both("diffuseRatio", a.diffuseRatio, b.diffuseRatio)) Num("diffuseRatio", *a.diffuseRatio, *b.diffuseRatio);
    Num("tau0", a.tau0, b.tau0);
    if (Both("cieSkyType", a.cieSkyType, b.cieSkyType)) Int("cieSkyType", *a.cieSkyType, *b.cieSkyType);
    if (Both("skyTemperatureK", a.skyTemperatureK, b.skyTemperatureK))
      Num("skyTemperatureK", *a.skyTemperatureK, *b.skyTemperatureK);
    Num("cloudCover", a.cloudCover, b.cloudCover);
    Int("spectral", a.spectral, b.spectral);
    Num("sunTemperatureK", a.sunTemperatureK, b.sunTemperatureK);
    Num("clearSky.pressure_hpa", a.clearSky.pressure_hpa, b.clearSky.pressure_hpa);
    Num("clearSky.ozone_cm", a.clearSky.ozone_cm, b.clearSky.ozone_cm);
    Num("clearSky.water_cm", a.clearSky.water_cm, b.clearSky.water_cm);
    Num("clearSky.groundAlbedo", a.clearSky.groundAlbedo, b.clearSky.groundAlbedo);
    Num("clearSky.forwardScatter", a.clearSky.forwardScatter, b.clearSky.forwardScatter);
    if (Both("extinctionPerKm", a.extinctionPerKm, b.extinctionPerKm))
      Vec("extinctionPerKm", *a.extinctionPerKm, *b.extinctionPerKm);
    if (Both("airlight", a.airlight, b.airlight)) Vec("airlight", *a.airlight, *b.airlight);
    Num("lengthUnit_m", a.lengthUnit_m, b.lengthUnit_m);
    Int("groundReflection", a.groundReflection, b.groundReflection);
    if (Both("optics", a.optics, b.optics)) {
      Num("optics.fNumber", a.optics->fNumber, b.optics->fNumber);
      Num("optics.transmittance", a.optics->transmittance, b.optics->transmittance);
      Num("optics.exposure_s", a.optics->exposure_s, b.optics->exposure_s);
      Int("optics.cos4", a.optics->cos4, b.optics->cos4);
      Num("optics.vignetting", a.optics->vignetting, b.optics->vignetting);
    }
    if (Both("ground", a.ground, b.ground)) {
      Num("ground.height", a.ground->height, b.ground->height);
      Material("ground.material", a.ground->material, b.ground->material);
      if (Both("ground.texture", a.ground->texture, b.ground->texture))
        Texture("ground.texture", *a.ground->texture, *b.ground->texture);
    }
    Int("lights.size", a.lights.size(), b.lights.size());
    for (size_t i = 0; i < std::min(a.lights.size(), b.lights.size()); ++i) {
      const std::string n = fmt::format("lights[{}]", i);
      Vec(n + ".position", a.lights[i].position, b.lights[i].position);
      Vec(n + ".intensity", a.lights[i].intensity, b.lights[i].intensity);
      Vec(n + ".axis", a.lights[i].axis, b.lights[i].axis);
      Num(n + ".exponent", a.lights[i].exponent, b.lights[i].exponent);
    }
    const RenderSettings &r = a.settings, &s = b.settings;
    Int("render.shadows", r.shadows, s.shadows);
    Int("render.samplesPerPixel", r.samplesPerPixel, s.samplesPerPixel);
    Num("render.exposure", r.exposure, s.exposure);
    if (Both("render.response", r.response, s.response)) {
      Int("render.response.kind", int(r.response->kind), int(s.response->kind));
      Num("render.response.gamma", r.response->gamma, s.response->gamma);
      Num("render.response.dFog", r.response->dFog, s.response->dFog);
      Num("render.response.dMax", r.response->dMax, s.response->dMax);
      Num("render.response.filmGamma", r.response->filmGamma, s.response->filmGamma);
      Num("render.response.lgHMid", r.response->lgHMid, s.response->lgHMid);
    }
    Int("render.maxDepth", r.maxDepth, s.maxDepth);
    Num("render.minWeight", r.minWeight, s.minWeight);
    Int("clouds.size", a.clouds.size(), b.clouds.size());
    for (size_t i = 0; i < std::min(a.clouds.size(), b.clouds.size()); ++i) {
      const Cloud &p = a.clouds[i], &q = b.clouds[i];
      const std::string n = fmt::format("clouds[{}]", i);
      Int(n + ".ellipsoids.size", p.ellipsoids.size(), q.ellipsoids.size());
      for (size_t k = 0; k < std::min(p.ellipsoids.size(), q.ellipsoids.size()); ++k) {
        Vec(fmt::format("{}.ellipsoids[{}].center", n, k), p.ellipsoids[k].center, q.ellipsoids[k].center);
        Vec(fmt::format("{}.ellipsoids[{}].radii", n, k), p.ellipsoids[k].radii, q.ellipsoids[k].radii);
      }
      Vec(n + ".albedo", p.albedo, q.albedo);
      Num(n + ".textureShare", p.textureShare, q.textureShare);
      Int(n + ".terms", p.terms, q.terms);
      Num(n + ".frequency", p.frequency, q.frequency);
      Num(n + ".contrast", p.contrast, q.contrast);
      Num(n + ".thresholdCentre", p.thresholdCentre, q.thresholdCentre);
      Num(n + ".thresholdEdge", p.thresholdEdge, q.thresholdEdge);
      Num(n + ".range", p.range, q.range);
    }
    Int("objects.size", a.objects.size(), b.objects.size());
    for (size_t i = 0; i < std::min(a.objects.size(), b.objects.size()); ++i) {
      const std::string n = fmt::format("objects[{}]", i);
      if (Both(n + ".model", a.objects[i].model, b.objects[i].model))
        Model(n + ".model", *a.objects[i].model, *b.objects[i].model);
      Vec(n + ".position", a.objects[i].position, b.objects[i].position);
      Num(n + ".azimuth_deg", a.objects[i].azimuth_deg, b.objects[i].azimuth_deg);
    }
  }
};

inline std::vector<std::string> SceneDifferences(const SceneDescription& a, const SceneDescription& b) {
  Differences d;
  d.Scene(a, b);
  return d.list;
}

}  // namespace etalon::test
