#include "etalon/pyramid/reference.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "etalon/core/colour.h"
#include "etalon/core/gaussian.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/stage.h"

namespace etalon {

double LevelSigma(double psfSigma_px, int level, int samplesPerSide) {
  const double s = std::ldexp(1.0, level);
  const double n = std::max(1, samplesPerSide);
  return std::sqrt(psfSigma_px * psfSigma_px / (s * s) + (1.0 / 12.0) / (n * n));
}

cv::Rect ProjectedFootprint(const Scene& scene, int objectIndex, bool includeShadow, int margin_px) {
  const SceneObject& o = scene.objects()[static_cast<size_t>(objectIndex)];
  const Bounds3& b = o.bounds;
  const int W = scene.camera.width(), H = scene.camera.height();
  // The image box of the convex hull of world points (Camera::HullImageBounds, which bounds the bent edges
  // of a distorted camera too); nullopt when there is no cheap bound (a point behind the camera), an empty
  // bounds when no pixel sees the hull (beyond the rays of a distorted camera).
  auto project = [&](const std::vector<Vec3>& pts, cv::Rect2d& box) {
    const std::optional<PixelBounds> image = scene.camera.HullImageBounds(pts);
    if (image && !image->IsEmpty())
      box = cv::Rect2d(image->lo.x, image->lo.y, image->hi.x - image->lo.x, image->hi.y - image->lo.y);
    return image;
  };
  std::vector<Vec3> pts;
  for (int i = 0; i < 8; ++i) pts.push_back(b.Corner(i));
  cv::Rect2d objBox;
  const std::optional<PixelBounds> obj = project(pts, objBox);
  if (!obj) return {0, 0, W, H};  // reaches behind the camera
  if (obj->IsEmpty()) return {};
  cv::Rect2d box = objBox;
  if (includeShadow && scene.lighting.sun && scene.ground && scene.lighting.sun->dirToSun.z > 0.05) {
    // The box's corners cast along the sun onto the ground: the shadow shell of §5.3 (the object and its
    // shadow are the two hulls, of the box and of the cast corners). A long shadow is
    // kept only up to one object size beyond the object: the part next to the object carries the shape,
    // and a template reaching the image border would forbid placements near it.
    const Vec3 s = scene.lighting.sun->dirToSun;
    std::vector<Vec3> shadow;
    for (int i = 0; i < 8; ++i) {
      const Vec3 c = b.Corner(i);
      const double h = std::max(0.0, c.z - scene.ground->height);
      shadow.push_back(c - s * (h / s.z));
    }
    cv::Rect2d shBox;
    const std::optional<PixelBounds> sh = project(shadow, shBox);
    if (sh && !sh->IsEmpty()) {
      const double grow = std::max(objBox.width, objBox.height);
      const cv::Rect2d cap(objBox.x - grow, objBox.y - grow, objBox.width + 2 * grow, objBox.height + 2 * grow);
      box = (box | shBox) & cap;
    }
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(box.x)) - margin_px);
  const int y0 = std::max(0, static_cast<int>(std::floor(box.y)) - margin_px);
  const int x1 = std::min(W, static_cast<int>(std::ceil(box.x + box.width)) + 1 + margin_px);
  const int y1 = std::min(H, static_cast<int>(std::ceil(box.y + box.height)) + 1 + margin_px);
  if (x1 <= x0 || y1 <= y0) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

cv::Rect LevelWindow(const cv::Rect& footprint, int level, int width, int height) {
  const int s = 1 << level;
  const int x0 = (footprint.x / s) * s, y0 = (footprint.y / s) * s;
  const int x1 = std::min(((footprint.x + footprint.width + s - 1) / s) * s, (width / s) * s);
  const int y1 = std::min(((footprint.y + footprint.height + s - 1) / s) * s, (height / s) * s);
  if (x1 - x0 < 2 * s || y1 - y0 < 2 * s) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

std::vector<Placement> PlacementsOf(const ReferenceRequest& req) {
  std::vector<Placement> p{{req.model, req.pose.ground, req.pose.azimuth_deg}};
  const double a = Radians(req.pose.azimuth_deg), c = std::cos(a), s = std::sin(a);
  for (const PlacedModel& m : req.carried) {
    const Vec3 d(c * m.position.x - s * m.position.y, s * m.position.x + c * m.position.y, m.position.z);
    p.push_back({m.model.get(), req.pose.ground + d, req.pose.azimuth_deg + m.azimuth_deg});
  }
  return p;
}

Reference RenderReference(const ReferenceRequest& req) {
  Reference ref;
  const std::vector<Placement> placements = PlacementsOf(req);
  Scene scene = PlaceOnStage(*req.stage, placements);
  scene.settings.samplesPerPixel = req.samplesPerSide * req.samplesPerSide;
  auto o = scene.camera.Project(req.pose.ground);
  if (o) ref.origin_px = *o;
  const cv::Rect r = ProjectedFootprint(scene, 0, req.includeShadow, req.margin_px);
  if (r.empty()) return ref;
  ref.rect = LevelWindow(r, req.level, scene.camera.width(), scene.camera.height());
  if (ref.rect.empty()) return ref;
  const RenderWindow w{ref.rect.x, ref.rect.y, ref.rect.width, ref.rect.height, 1 << req.level};
  const VisibleSurfaces vs = TraceVisible(scene, w);
  const ShadedImage sh = Shade(scene, scene.lighting, vs);
  ref.stats = vs.stats;
  ref.stats.shadowRays = sh.stats.shadowRays;
  ref.stats.shadowRaysSkipped = sh.stats.shadowRaysSkipped;
  const double sigma = LevelSigma(req.psfSigma_px, req.level, req.samplesPerSide);
  ref.image = GaussianBlur(LuminanceImage(sh.radiance), sigma);
  if (req.skyTwin && scene.lighting.sun) {
    Lighting skyOnly = scene.lighting;
    skyOnly.sun->irradiance = Rgb(0.0);
    ref.skyImage = GaussianBlur(LuminanceImage(Shade(scene, skyOnly, vs).radiance), sigma);
  }
  ref.mask = cv::Mat(vs.height, vs.width, CV_8U);
  ref.objectMask = cv::Mat(vs.height, vs.width, CV_8U);
  ref.fixedMask = cv::Mat(vs.height, vs.width, CV_8U);
  const int aov = vs.AovSample();
  for (int i = 0; i < vs.height; ++i)
    for (int j = 0; j < vs.width; ++j) {
      const SurfaceSample& a = vs.At(i, j, aov);
      ref.objectMask.at<std::uint8_t>(i, j) = a.id == kCandidateId ? 255 : 0;
      ref.fixedMask.at<std::uint8_t>(i, j) = a.id > kCandidateId ? 255 : 0;
      ref.mask.at<std::uint8_t>(i, j) =
          (a.id == kCandidateId || (a.id == 1 && sh.shadow.at<std::uint8_t>(i, j))) ? 255 : 0;
    }
  if (cv::countNonZero(ref.fixedMask) == 0) ref.fixedMask.release();
  ref.visible = cv::countNonZero(ref.mask) > 0;
  return ref;
}

}  // namespace etalon
