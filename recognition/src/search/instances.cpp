// Several objects in one photo (search.max_instances): each object found joins the stage as known content
// before the next search, and the set is verified jointly by synthesis at the end.
//
// Suppressing a found object by its own rendered footprint (its object mask and its shadow, not a box)
// leaves a touching or partly hidden neighbour its visible pixels; rendering the found object into every
// later reference makes those references show it hiding and shading their candidate as the photo does.
// The verification re-renders each instance with all the others in its scene and re-matches it at full
// resolution on its own support: an instance that only existed because a neighbour was not yet known (a
// candidate straddling two parts, found before either) no longer explains its pixels and is dropped.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "etalon/renderer/render.h"
#include "search.h"

namespace etalon::search {

namespace {

// Two upright objects may share at most this fraction of the smaller one's footprint: touching parts share
// none, and a millimetre of pose error along a 5 cm edge is ~2 % of a 6 cm part's footprint.
constexpr double kMaxFootprintOverlap = 0.1;

// Footprint grid: the model's top view over its widest extent, in this many pixels across.
constexpr int kFootprintPixels = 161;

// The number of `a`'s footprint pixels (placed at ga, turned by aa) that fall on `b`'s (at gb, turned by ab).
int SharedFootprintPixels(const TopView& a, const Vec3& ga, double aa_deg, const TopView& b, const Vec3& gb,
                          double ab_deg) {
  const double ca = (a.height_m.cols - 1) / 2.0, cb = (b.height_m.cols - 1) / 2.0;
  const double ra = Radians(aa_deg), rb = Radians(ab_deg);
  int shared = 0;
  for (int i = 0; i < a.height_m.rows; ++i)
    for (int j = 0; j < a.height_m.cols; ++j) {
      if (a.height_m.at<float>(i, j) <= 0) continue;
      // a's model frame → world → b's model frame → b's pixel.
      const double x = (j - ca) * a.pixel_m, y = (ca - i) * a.pixel_m;
      const double wx = ga.x + std::cos(ra) * x - std::sin(ra) * y, wy = ga.y + std::sin(ra) * x + std::cos(ra) * y;
      const double dx = wx - gb.x, dy = wy - gb.y;
      const double bx = std::cos(rb) * dx + std::sin(rb) * dy, by = -std::sin(rb) * dx + std::cos(rb) * dy;
      const int bj = static_cast<int>(std::lround(bx / b.pixel_m + cb)),
                bi = static_cast<int>(std::lround(cb - by / b.pixel_m));
      if (bi >= 0 && bj >= 0 && bi < b.height_m.rows && bj < b.height_m.cols && b.height_m.at<float>(bi, bj) > 0)
        ++shared;
    }
  return shared;
}

}  // namespace

void Search::MeasureFootprints() {
  footprints_.assign(models_.size(), TopView{});
  tbb::parallel_for(size_t(0), models_.size(), [&](size_t m) {
    const Bounds3& b = models_[m].model->bounds;
    const double reach = std::max({std::fabs(b.lo.x), std::fabs(b.hi.x), std::fabs(b.lo.y), std::fabs(b.hi.y)});
    const double side = 2.0 * reach;
    if (!b.IsBounded() || !(side > 0)) return;  // no footprint: never found colliding
    footprints_[m] = RenderTopView(*models_[m].model, 0.0, side, side / (kFootprintPixels - 1), 1);
  });
}

bool Search::CollidesWithInstances(const Candidate& c) const {
  if (footprints_.empty()) return false;  // a single-object search measures none
  const TopView& fc = footprints_[static_cast<size_t>(c.model)];
  if (fc.height_m.empty()) return false;
  const double areaC = cv::countNonZero(fc.height_m > 0) * fc.pixel_m * fc.pixel_m;
  for (const Found& f : instances_) {
    const Candidate& o = f.instance;
    const TopView& fo = footprints_[static_cast<size_t>(o.model)];
    if (fo.height_m.empty()) continue;
    const double areaO = cv::countNonZero(fo.height_m > 0) * fo.pixel_m * fo.pixel_m;
    const double shared =
        SharedFootprintPixels(fc, c.ground, c.azimuth_deg, fo, o.ground, o.azimuth_deg) * fc.pixel_m * fc.pixel_m;
    if (shared > kMaxFootprintOverlap * std::min(areaC, areaO)) return true;
  }
  return false;
}

void Search::SuppressInstance(const Candidate& c) {
  // The object alone on the stage as it is now (the fixed content and the instances found so far hide and
  // shade it as in the photo): its pixels and the ground it shades join the fixed content's masks.
  const Placement p{&ModelOf(c.model), c.ground, c.azimuth_deg};
  const Scene scene = PlaceOnStage(stage_, {&p, 1});
  const cv::Rect footprint = ProjectedFootprint(scene, 0, true, 2);
  stage_.fixedObjects.push_back(PlacedModel{models_[static_cast<size_t>(c.model)].model, c.ground, c.azimuth_deg});
  if (footprint.empty()) return;
  const RenderOutput r =
      etalon::Render(scene, RenderWindow{footprint.x, footprint.y, footprint.width, footprint.height, 1});
  const cv::Mat shadow = (r.shadow > 0) & (r.id == 1);
  const cv::Mat object = r.id == kCandidateId;
  if (fixedFull_.empty()) {  // (a new matrix: the stage's own masks stay as rendered)
    fixedFull_ = cv::Mat::zeros(photo_.size(), CV_8U);
    fixedShadowFull_ = cv::Mat::zeros(photo_.size(), CV_8U);
  }
  if (suppressedFull_.empty()) suppressedFull_ = cv::Mat::zeros(photo_.size(), CV_8U);
  cv::Mat f = fixedFull_(footprint), fs = fixedShadowFull_(footprint), sf = suppressedFull_(footprint);
  f |= shadow | object;
  fs |= shadow;
  sf |= object;  // not the shadow: another part may stand in it
  UpdateFixedLevels();
}

bool Search::IsNewInstance(const Candidate& c) const {
  // The same object found again: its origin within a quarter of the smaller part's image diagonal of an
  // instance's (two parts cannot stand that close without interpenetrating).
  for (const Found& found : instances_) {
    const Candidate& f = found.instance;
    const double size =
        std::min(shapes_[static_cast<size_t>(c.model)].diameter_px, shapes_[static_cast<size_t>(f.model)].diameter_px);
    if (glm::length(c.position_px - f.position_px) < 0.25 * size) return false;
  }
  return true;
}

int Search::PeaksPerReference() const { return 2 + std::clamp(conditions_.search.maxInstances - 1, 0, 6); }

bool Search::Explained(const Candidate& c) const {
  if (!IsNewInstance(c)) return true;
  const double size = shapes_[static_cast<size_t>(c.model)].diameter_px;
  for (const Candidate& r : rejected_)
    if (r.model == c.model && glm::length(c.position_px - r.position_px) < 0.25 * size) return true;
  if (suppressedFull_.empty()) return false;
  const int x = static_cast<int>(std::lround(c.position_px.x)), y = static_cast<int>(std::lround(c.position_px.y));
  return x >= 0 && y >= 0 && x < suppressedFull_.cols && y < suppressedFull_.rows &&
         suppressedFull_.at<std::uint8_t>(y, x) != 0;
}

void Search::VerifyInstances() {
  if (instances_.size() < 2) return;
  // Back to the stage's own fixed content: each instance's reference now carries the others itself.
  stage_.fixedObjects.resize(baseFixed_);
  fixedFull_ = baseFixedFull_;
  fixedShadowFull_ = baseFixedShadowFull_;
  fixedShadow_.clear();
  photoSupport_.clear();
  if (!fixedFull_.empty()) UpdateFixedLevels();
  const Clock::time_point t0 = Clock::now();
  while (!instances_.empty()) {
    std::vector<Found> checked = instances_;
    tbb::parallel_for(size_t(0), checked.size(), [&](size_t i) {
      Stage stage = stage_;
      for (size_t j = 0; j < instances_.size(); ++j)
        if (j != i) {
          const Candidate& o = instances_[j].instance;
          stage.fixedObjects.push_back(
              PlacedModel{models_[static_cast<size_t>(o.model)].model, o.ground, o.azimuth_deg});
        }
      Candidate& c = checked[i].instance;
      ReferenceRequest rq;
      rq.stage = &stage;
      rq.model = &ModelOf(c.model);
      rq.pose = Pose{c.ground, c.azimuth_deg};
      rq.samplesPerSide = options_.finalSamplesPerSide;
      rq.psfSigma_px = psfSigma_px_;
      rq.margin_px = 3;
      rq.skyTwin = fitLight_;
      MatchAndFit(c, Render(rq), 0, 2.0);
      const auto g = GroundPointAt(stage_.camera, groundZ_, c.position_px);
      if (g) c.ground = *g;
      if (!c.levelScores.empty()) c.levelScores.back() = c.score;
    });
    // Drop the least credible instance that fails and verify the rest again (without it, its neighbours'
    // references change); stop when all pass.
    size_t worst = checked.size();
    for (size_t i = 0; i < checked.size(); ++i)
      if (checked[i].instance.score < options_.detectThreshold &&
          (worst == checked.size() || checked[i].instance.score < checked[worst].instance.score))
        worst = i;
    if (worst == checked.size()) {
      instances_ = std::move(checked);
      break;
    }
    instances_.erase(instances_.begin() + static_cast<std::ptrdiff_t>(worst));
  }
  std::stable_sort(instances_.begin(), instances_.end(),
                   [](const Found& a, const Found& b) { return a.instance.score > b.instance.score; });
  result_.timing.verify_ms += Ms(t0, Clock::now());
}

}  // namespace etalon::search
