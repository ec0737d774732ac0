#include "part_features.h"

#include <fmt/format.h>

#include <algorithm>

namespace etalon::parts {
namespace {

constexpr double kMaxTop_m = 0.04;  // no part is taller

enum class Kind { kHole, kBoss, kNotch };

// A feature turned by any rotation must land clear of itself: its centre at least two radii and a
// millimetre from the origin (a turn by 60° moves it by its distance from the origin).
bool OffCentre(const Vec2& at, double radius) { return glm::length(at) >= 2 * radius + 0.001; }

Json WithCut(const Json& csg, Json cut) {
  if (csg.contains("difference") && !csg.contains("transform")) {
    Json j = csg;
    j["difference"].push_back(std::move(cut));
    return j;
  }
  return Difference(csg, {std::move(cut)});
}

std::optional<Feature> HoleAt(const PartShape& s, const FeatureSite& site, double least, Rng& rng) {
  const double r = site.room_m * rng.Uniform(0.55, 0.85);
  if (r < least || !OffCentre(site.at, r)) return std::nullopt;
  Json cut = Placed(Cylinder(Vec3(site.at, -kOver_m), Vec3(site.at, site.topZ_m + kOver_m), r), site.frame_deg);
  return Feature{WithCut(s.csg, std::move(cut)), fmt::format("an off-centre hole {} mm across", Mm(2 * r))};
}

// A boss stands on the ground through the part, so it also holds where the part is thinner than its radius.
std::optional<Feature> BossAt(const PartShape& s, const FeatureSite& site, double least, Rng& rng) {
  const double r = std::max(site.room_m * rng.Uniform(0.6, 1.0), least);
  if (!OffCentre(site.at, r) || kMaxTop_m - site.topZ_m < 0.003) return std::nullopt;
  const double top = site.topZ_m + Draw(rng, 0.003, std::min(0.01, kMaxTop_m - site.topZ_m));
  const bool cone = rng.Uniform() < 0.4;
  Json boss = cone ? Cone(Vec3(site.at, 0), r, Vec3(site.at, top), r * rng.Uniform(0.4, 0.8))
                   : Cylinder(Vec3(site.at, 0), Vec3(site.at, top), r);
  return Feature{
      Union({s.csg, Placed(std::move(boss), site.frame_deg)}),
      fmt::format("a {}boss {} mm across and {} mm tall", cone ? "conical " : "", Mm(2 * r), Mm(top - site.topZ_m))};
}

// A notch cut into the outline, through the part's whole height.
std::optional<Feature> NotchAt(const PartShape& s, const FeatureSite& site, double least, Rng& rng) {
  const double depth = std::max(site.room_m * rng.Uniform(0.35, 0.6), 1.3 * least);
  const double width = std::clamp(depth * rng.Uniform(0.8, 1.5), 1.6 * least, site.span_m);
  if (depth > 0.6 * site.room_m || width < 1.6 * least) return std::nullopt;
  const Vec3 lo(site.at.x - depth, site.at.y - width / 2, -kOver_m);
  const Vec3 hi(site.at.x + kOver_m, site.at.y + width / 2, kMaxTop_m + kOver_m);
  return Feature{WithCut(s.csg, Placed(Box(lo, hi), site.frame_deg)),
                 fmt::format("a notch {} mm wide and {} mm deep", Mm(width), Mm(depth))};
}

}  // namespace

std::optional<Feature> DrawFeature(const PartShape& shape, double size_m, Rng& rng) {
  if (shape.sites.empty()) return std::nullopt;
  const double least = std::max(0.035 * size_m, 0.0015);  // a hole's or boss's least radius
  for (int attempt = 0; attempt < 24; ++attempt) {
    const Kind kind = static_cast<Kind>(rng.UniformInt(0, 2));
    const FeatureSite& site = shape.sites[static_cast<size_t>(rng.UniformInt(0, int(shape.sites.size()) - 1))];
    if ((kind == Kind::kNotch) != site.edge) continue;
    std::optional<Feature> f = kind == Kind::kHole   ? HoleAt(shape, site, least, rng)
                               : kind == Kind::kBoss ? BossAt(shape, site, least, rng)
                                                     : NotchAt(shape, site, least, rng);
    if (f) return f;
  }
  return std::nullopt;
}

}  // namespace etalon::parts
