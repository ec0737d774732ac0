#include "scene_layout.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "case_values.h"
#include "etalon/core/error.h"
#include "etalon/core/geometry2d.h"
#include "etalon/renderer/render.h"
#include "framing.h"

namespace etalon::synth {
namespace {

constexpr int kContentRounds = 5;        // drawings of the scene's objects (a set that cannot be laid out is redrawn)
constexpr int kLayoutAttempts = 100;     // layouts of one drawing
constexpr int kMaxPlacementTries = 200;  // places for one object within a layout
constexpr double kTouchGap_m = 5e-4;     // a part put against another: footprints 0.5 mm apart

// The smallest pixel margin of a placed object's box to the image border.
double Margin(const SynthOptions& o) { return std::max(2.0, o.marginFraction * std::min(o.width, o.height)); }

bool BoxInImage(const Camera& cam, const Model& m, const Vec3& position, double azimuth_deg, double margin) {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  return ProjectBox(cam, PlacedCorners(m.bounds, position, azimuth_deg), x0, y0, x1, y1) && x0 >= margin &&
         y0 >= margin && x1 <= cam.width() - 1 - margin && y1 <= cam.height() - 1 - margin;
}

// True when the footprint keeps clear of every placed object's.
bool Clear(const std::vector<Vec2>& footprint, const std::vector<const LayoutItem*>& placed) {
  return std::all_of(placed.begin(), placed.end(),
                     [&](const LayoutItem* p) { return ConvexSeparation(footprint, p->footprint) > 0; });
}

Vec3 OnBeltRounded(const Vec3& p) { return Vec3(Quantize(p.x, 5), Quantize(p.y, 5), 0.0); }

// The object at a pixel drawn uniformly in [x0, x1] × [y0, y1], cast onto the belt.
bool PlaceAtPixel(const Camera& cam, double x0, double y0, double x1, double y1, LayoutItem& item, Rng& rng) {
  const double x = rng.Uniform(x0, x1);
  const double y = rng.Uniform(y0, y1);
  const auto X = OnBelt(cam, x, y);
  if (!X) return false;
  item.position = OnBeltRounded(*X);
  return true;
}

// The object where the image shows it over (or under) `anchor`: at a pixel of the anchor's projected box.
bool PlaceOverlapping(const Camera& cam, const LayoutItem& anchor, LayoutItem& item, Rng& rng) {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  ProjectBox(cam, PlacedCorners(anchor.model->bounds, anchor.position, anchor.azimuth_deg), x0, y0, x1, y1);
  return PlaceAtPixel(cam, x0, y0, x1, y1, item, rng);
}

// The object right against `anchor`, on a random side: moved out from the anchor's origin along a random
// direction until their footprints are kTouchGap_m apart (bisection; overlapping is an interval along a line).
void PlaceTouching(const LayoutItem& anchor, LayoutItem& item, Rng& rng) {
  const double theta = rng.Uniform(0.0, 2 * kPi);
  const Vec3 dir(std::cos(theta), std::sin(theta), 0.0);
  auto reach = [](const Model& m) {
    return glm::length(Vec2(m.bounds.hi - m.bounds.lo)) + glm::length(Vec2(m.bounds.Center()));
  };
  double lo = 0, hi = reach(*anchor.model) + reach(*item.model) + 0.01;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    const auto fp = Footprint(*item.model, anchor.position + mid * dir, item.azimuth_deg);
    (ConvexSeparation(fp, anchor.footprint) >= kTouchGap_m ? hi : lo) = mid;
  }
  item.position = OnBeltRounded(anchor.position + hi * dir);
}

// Counts, for every part, the pixel centres inside its projected box that see it alone and those that see it
// among all the objects (rays against the objects only: the belt hides nothing that stands on it).
void MeasureVisibility(const Camera& cam, SceneLayout& layout) {
  Scene all;
  all.camera = cam;
  all.ground.reset();
  for (const auto* group : {&layout.parts, &layout.distractors})
    for (const LayoutItem& it : *group) all.AddObject(*it.model, it.position, it.azimuth_deg);
  all.Finalize();
  for (size_t i = 0; i < layout.parts.size(); ++i) {
    LayoutItem& p = layout.parts[i];
    Scene alone;
    alone.camera = cam;
    alone.ground.reset();
    alone.AddObject(*p.model, p.position, p.azimuth_deg);
    alone.Finalize();
    double bx0 = 0, by0 = 0, bx1 = 0, by1 = 0;
    ProjectBox(cam, PlacedCorners(p.model->bounds, p.position, p.azimuth_deg), bx0, by0, bx1, by1);
    const int x0 = std::max(0, static_cast<int>(std::floor(bx0)));
    const int y0 = std::max(0, static_cast<int>(std::floor(by0)));
    const int x1 = std::min(cam.width() - 1, static_cast<int>(std::ceil(bx1)));
    const int y1 = std::min(cam.height() - 1, static_cast<int>(std::ceil(by1)));
    p.alonePx = p.visiblePx = 0;
    int lx = x1 + 1, ly = y1 + 1, hx = x0 - 1, hy = y0 - 1;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Ray ray = cam.PrimaryRay(x, y);
        if (TraceRay(alone, ray).id != 2) continue;
        ++p.alonePx;
        lx = std::min(lx, x), ly = std::min(ly, y), hx = std::max(hx, x), hy = std::max(hy, y);
        if (TraceRay(all, ray).id == 2 + static_cast<int>(i)) ++p.visiblePx;
      }
    p.aloneBox = p.alonePx > 0 ? cv::Rect(lx, ly, hx - lx + 1, hy - ly + 1) : cv::Rect();
  }
}

// The scene's objects, not yet placed (docs: the draw order of DrawSceneLayout).
SceneLayout DrawContent(const SynthOptions& o, const std::vector<std::shared_ptr<const Model>>& bank,
                        std::uint64_t distractorBankSeed, const LayoutItem* first, Rng& rng) {
  SceneLayout content;
  if (first) {
    const int parts = rng.UniformInt(o.partsMin, o.partsMax);
    const bool close = rng.Uniform() < o.closeFraction;
    const bool overlapping = rng.Uniform() < 0.5;
    content.parts.push_back(*first);
    content.parts[0].footprint = Footprint(*first->model, first->position, first->azimuth_deg);
    for (int j = 1; j < parts; ++j) {
      LayoutItem p;
      p.bankIndex = rng.UniformInt(0, static_cast<int>(bank.size()) - 1);
      p.model = bank[static_cast<size_t>(p.bankIndex)];
      p.azimuth_deg = WrapDeg(Quantize(rng.Uniform(0.0, 360.0), 4));
      if (close && j == 1) {
        p.closeTo = 0;
        p.placement = overlapping ? "overlapping" : "touching";
      }
      content.parts.push_back(std::move(p));
    }
  }
  // A distractor-only case has at least one distractor.
  const int lo = first ? o.distractorsMin : std::max(1, o.distractorsMin);
  const int distractors = rng.UniformInt(lo, std::max(lo, o.distractorsMax));
  for (int j = 0; j < distractors; ++j) {
    const Distractor d = DrawDistractor(rng, distractorBankSeed);
    LayoutItem it;
    it.model = d.model;
    it.kind = d.kind;
    it.azimuth_deg = WrapDeg(Quantize(rng.Uniform(0.0, 360.0), 4));
    content.distractors.push_back(std::move(it));
  }
  return content;
}

// Places every object but the first part (framed already), in order; false when one finds no place.
bool PlaceAll(const Camera& cam, double margin, SceneLayout& layout, Rng& rng) {
  std::vector<const LayoutItem*> placed;
  if (!layout.parts.empty()) placed.push_back(&layout.parts[0]);
  auto place = [&](LayoutItem& it, const std::string& wanted) {
    for (int t = 0; t < kMaxPlacementTries; ++t) {
      if (it.closeTo >= 0) {
        // Overlapping in the image is impossible from some viewpoints (straight above): half the tries, then
        // touching.
        const LayoutItem& anchor = layout.parts[static_cast<size_t>(it.closeTo)];
        it.placement = wanted == "overlapping" && t < kMaxPlacementTries / 2 ? "overlapping" : "touching";
        if (it.placement == "touching")
          PlaceTouching(anchor, it, rng);
        else if (!PlaceOverlapping(cam, anchor, it, rng))
          continue;
      } else if (!PlaceAtPixel(cam, margin, margin, cam.width() - 1 - margin, cam.height() - 1 - margin, it, rng)) {
        continue;
      }
      it.footprint = Footprint(*it.model, it.position, it.azimuth_deg);
      if (!BoxInImage(cam, *it.model, it.position, it.azimuth_deg, margin) || !Clear(it.footprint, placed)) continue;
      placed.push_back(&it);
      return true;
    }
    return false;
  };
  for (size_t j = 1; j < layout.parts.size(); ++j)
    if (!place(layout.parts[j], layout.parts[j].placement)) return false;
  for (LayoutItem& d : layout.distractors)
    if (!place(d, "")) return false;
  return true;
}

}  // namespace

std::vector<Vec2> Footprint(const Model& model, const Vec3& position, double azimuth_deg) {
  std::vector<Vec2> pts;
  for (const Vec3& c : PlacedCorners(model.bounds, position, azimuth_deg)) pts.emplace_back(c.x, c.y);
  return ConvexHull(pts);
}

SceneLayout DrawSceneLayout(const SynthOptions& o, const std::vector<std::shared_ptr<const Model>>& bank,
                            std::uint64_t distractorBankSeed, const Camera& camera, const LayoutItem* first, Rng& rng,
                            int index) {
  const double margin = Margin(o);
  SceneLayout content;
  for (int round = 0; round < kContentRounds; ++round) {
    content = DrawContent(o, bank, distractorBankSeed, first, rng);
    for (int attempt = 0; attempt < kLayoutAttempts; ++attempt) {
      SceneLayout layout = content;
      if (!PlaceAll(camera, margin, layout, rng)) continue;
      MeasureVisibility(camera, layout);
      const bool visible = std::all_of(layout.parts.begin(), layout.parts.end(), [&](const LayoutItem& p) {
        return p.alonePx > 0 && p.visiblePx >= o.visibleMin * p.alonePx;
      });
      if (visible) return layout;
    }
  }
  throw InputError("", "",
                   fmt::format("case {}: no layout of its parts and distractors satisfies the constraints after {} "
                               "drawings of {} attempts (the image is too small for them; lower --parts or "
                               "--distractors)",
                               index, kContentRounds, kLayoutAttempts));
}

}  // namespace etalon::synth
