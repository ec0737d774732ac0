#include "etalon/recognition/conditions.h"

#include <fmt/format.h>

#include <cmath>

namespace etalon {

Conditions ParseConditions(const JsonReader& j) {
  Conditions c;
  j.ExpectObject();
  // `objects` are known fixed content (a fixture on the belt, the buildings around a landmark): rendered
  // into every reference, never reported.
  c.scene = ParseSceneDescription(j, {"search", "psf", "camera_response", "uncertainty"}, /*allowObjects=*/true);
  if (j.Has("search")) {
    const JsonReader s = j["search"];
    s.CheckKeys({"azimuth_step_deg", "azimuth_range_deg", "region", "max_instances", "fixed_content"});
    if (s.Has("max_instances")) c.search.maxInstances = s["max_instances"].IntIn(1, kMaxInstances);
    if (s.Has("fixed_content")) {
      const std::string f = s["fixed_content"].String();
      if (f != "masked" && f != "carried") s["fixed_content"].Fail("must be \"masked\" or \"carried\"");
      c.search.carryFixedContent = f == "carried";
      // Carried content moves with the one candidate; several instances each need it still.
      if (c.search.carryFixedContent && c.search.maxInstances > 1)
        s["fixed_content"].Fail("\"carried\" needs max_instances 1 (several instances keep the content still)");
    }
    if (s.Has("azimuth_step_deg")) {
      const double st = s["azimuth_step_deg"].Number();
      if (!(st >= 0.1 && st <= 180)) s["azimuth_step_deg"].Fail(fmt::format("must be in [0.1, 180], got {}", st));
      c.search.azimuthStep_deg = st;
    }
    if (s.Has("azimuth_range_deg")) {
      const JsonReader r = s["azimuth_range_deg"];
      if (!r.IsArray() || r.Size() != 2) r.Fail("must be [from, to] in degrees");
      c.search.azimuthFrom_deg = r.At(0).Number();
      c.search.azimuthTo_deg = r.At(1).Number();
      if (c.search.azimuthTo_deg < c.search.azimuthFrom_deg) r.Fail("needs from <= to");
      if (c.search.azimuthTo_deg - c.search.azimuthFrom_deg > 360) r.Fail("spans more than 360 degrees");
      c.search.fullCircle = c.search.azimuthTo_deg - c.search.azimuthFrom_deg >= 360;
    }
    if (s.Has("region")) {
      const JsonReader r = s["region"];
      if (!r.IsArray() || r.Size() != 4) r.Fail("must be [x, y, w, h] in pixels");
      const cv::Rect rr(r.At(0).Int(), r.At(1).Int(), r.At(2).Int(), r.At(3).Int());
      if (rr.width <= 0 || rr.height <= 0) r.Fail("width and height must be > 0");
      const cv::Rect img(0, 0, c.scene.camera.width, c.scene.camera.height);
      if ((rr & img) != rr) r.Fail(fmt::format("must lie inside the {}x{} image", img.width, img.height));
      c.search.region = rr;
    }
  }
  if (j.Has("uncertainty")) {
    const JsonReader u = j["uncertainty"];
    u.CheckKeys({"camera_position_m", "camera_angle_deg", "focal_rel", "sun_angle_deg"});
    Uncertainty v;
    auto size = [&u](const char* key) { return u.Has(key) ? u[key].NonNegative() : 0.0; };
    v.cameraPosition_m = size("camera_position_m");
    v.cameraAngle_deg = size("camera_angle_deg");
    v.focalRel = size("focal_rel");
    v.sunAngle_deg = size("sun_angle_deg");
    c.uncertainty = v;
  }
  if (j.Has("psf")) {
    const JsonReader p = j["psf"];
    p.CheckKeys({"sigma_px", "model"});
    if (p.Has("model") && p["model"].String() != "gaussian") p["model"].Fail("only \"gaussian\" is supported");
    c.psfSigma_px = p["sigma_px"].NumberIn(0, 50);
  }
  if (j.Has("camera_response")) {
    const JsonReader r = j["camera_response"];
    if (r.IsString()) {
      const std::string s = r.String();
      if (s == "srgb")
        c.response.kind = CameraResponse::Kind::kSrgb;
      else if (s == "linear")
        c.response.kind = CameraResponse::Kind::kLinear;
      else
        r.Fail("must be \"srgb\", \"linear\" or {\"gamma\": g}");
    } else {
      r.CheckKeys({"gamma"});
      const double g = r["gamma"].Number();
      if (!(g >= 0.2 && g <= 5)) r["gamma"].Fail(fmt::format("must be in [0.2, 5], got {}", g));
      c.response.kind = CameraResponse::Kind::kGamma;
      c.response.gamma = g;
    }
  }
  return c;
}

Conditions LoadConditions(const std::string& file) {
  const JsonDocument doc = JsonDocument::Load(file);
  return ParseConditions(doc.Root());
}

}  // namespace etalon
