#include "search.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "etalon/core/error.h"
#include "etalon/pyramid/image_pyramid.h"
#include "etalon/recognition/noise.h"
#include "etalon/recognition/photometry.h"
#include "etalon/recognition/psf.h"
#include "etalon/renderer/render.h"

namespace etalon::search {

Search::Search(const cv::Mat& photo, int bitDepth, const Conditions& conditions, const std::vector<LoadedModel>& models,
               const RecognizeOptions& options)
    : photo_(photo),
      bitDepth_(bitDepth),
      conditions_(conditions),
      models_(models),
      options_(options),
      start_(Clock::now()) {
  if (models.empty()) throw InputError("", "--models", "no candidate models given");
  const SceneDescription& sd = conditions.scene;
  if (photo.cols != sd.camera.width || photo.rows != sd.camera.height)
    throw InputError(sd.file, "camera",
                     fmt::format("the photo is {}x{} but the camera is {}x{}", photo.cols, photo.rows, sd.camera.width,
                                 sd.camera.height));
  if (!sd.ground) throw InputError(sd.file, "ground", "recognition needs a ground plane: objects stand on it");
  // The photo's stage — camera, lighting with its sky table, ground, settings — built once and shared by
  // every reference (placing a candidate on it is the per-reference step).
  stage_ = BuildStage(sd);
  groundZ_ = sd.ground->height;
  fitLight_ = options.photometricFit && stage_.lighting.sun.has_value();
  // Carried fixed content goes with each reference's candidate (ReferenceRequest::carried) instead: the
  // stage keeps none, so nothing of the photo is left out for it.
  if (conditions.search.carryFixedContent) carried_ = std::exchange(stage_.fixedObjects, {});
  baseFixed_ = stage_.fixedObjects.size();
}

RecognitionResult Search::Run() {
  MeasurePhoto();
  PlanHypotheses();
  MeasureShapes();
  ChooseLevels();
  const int localise = localiseLevel_, coarsest = coarsestLevel_;
  const int maxInstances = std::max(1, conditions_.search.maxInstances);
  if (maxInstances > 1) MeasureFootprints();
  // `fresh`: the first coarse pass was swept knowing every object found so far. Later objects take their
  // candidates from the photo's first pass (CoarsePasses); only when that gives nothing new is it swept
  // again, with the objects found in the references — then the search ends when still nothing credible
  // is left. The searches are bounded: one per object that may be found and four more (rejected candidates
  // and fresh passes).
  bool fresh = true;
  for (int tries = 0; static_cast<int>(instances_.size()) < maxInstances && tries < maxInstances + 4; ++tries) {
    // Every object's search starts from the levels the photo's plan chose (CoarsePasses may move them).
    localiseLevel_ = localise;
    coarsestLevel_ = coarsest;
    std::vector<Candidate> keep = FindOne();
    if (tries == 0) Decide(keep);
    const bool credible = !keep.empty() && keep[0].score >= options_.detectThreshold;
    // A candidate at an object found, or one that would stand inside one, is a wrong explanation of pixels
    // that object already explains (or of what it hides): it is not reported, later searches skip its
    // place (Explained), and the search goes on — its pixels stay, a neighbour may be seen there.
    const bool rejected = credible && (!IsNewInstance(keep[0]) || CollidesWithInstances(keep[0]));
    if (rejected) rejected_.push_back(keep[0]);
    if (!credible || rejected) {
      if (!fresh) {
        firstPass_.clear();
        fresh = true;
        continue;
      }
      if (!credible) break;
      continue;
    }
    Found f{keep[0], std::nullopt, 0.0};
    const auto other =
        std::find_if(keep.begin(), keep.end(), [&](const Candidate& c) { return c.model != keep[0].model; });
    if (other != keep.end()) {
      f.runnerUp = *other;
      f.margin = keep[0].jointScore - other->jointScore;
    }
    instances_.push_back(f);
    if (static_cast<int>(instances_.size()) < maxInstances) SuppressInstance(keep[0]);
    fresh = false;
  }
  if (maxInstances > 1) VerifyInstances();
  for (const Found& f : instances_) result_.instances.push_back(f.instance);
  if (!instances_.empty()) {
    // The top-level answer is instances[0], with its own search's type decision.
    result_.best = instances_[0].instance;
    result_.runnerUp = instances_[0].runnerUp;
    result_.margin = instances_[0].margin;
  }
  result_.detected = !instances_.empty();
  FillTiming();
  return std::move(result_);
}

std::vector<Candidate> Search::FindOne() {
  const auto tSweep = Clock::now();
  std::vector<Candidate> pool = CoarsePasses();
  result_.timing.sweep_ms += Ms(tSweep, Clock::now());
  const auto tRefine = Clock::now();
  std::vector<Candidate> keep = SelectCandidates(std::move(pool));
  RefineLevels(keep);
  result_.timing.refine_ms += Ms(tRefine, Clock::now());
  const auto tAzimuth = Clock::now();
  ClimbAndConfirm(keep);
  result_.timing.azimuth_ms += Ms(tAzimuth, Clock::now());
  Conclude(keep);
  return keep;
}

void Search::MeasurePhoto() {
  // Photometry: linear luminance, the domain the references are rendered in.
  linear_ = LinearLuminance(photo_, bitDepth_, conditions_.response);
  // The photo's optical quality (§6.2.4): a given PSF replaces the estimate (only the noise is measured).
  const auto tPsf = Clock::now();
  if (conditions_.psfSigma_px) {
    result_.noiseSigma = EstimateNoiseSigma(GreyInPhotoUnits(photo_));
    result_.psfSigma_px = *conditions_.psfSigma_px;
  } else {
    const PsfEstimate est = EstimatePsf(GreyInPhotoUnits(photo_));
    result_.noiseSigma = est.noiseSigma;
    result_.psfEstimated = true;
    result_.psfSigma_px = est.edgeFound ? est.psf.sigma_px : 1.0;
  }
  result_.timing.psf_ms = Ms(tPsf, Clock::now());
  psfSigma_px_ = options_.psfAdaptation ? result_.psfSigma_px : 0.0;
}

void Search::PlanHypotheses() {
  const Camera& camera = stage_.camera;
  const SearchSpec& search = conditions_.search;
  region_ = search.region.value_or(cv::Rect(0, 0, camera.width(), camera.height()));
  const Vec2 centre(region_.x + 0.5 * (region_.width - 1), region_.y + 0.5 * (region_.height - 1));
  if (!GroundPointAt(camera, groundZ_, centre))
    throw InputError(conditions_.scene.file, search.region ? "search.region" : "camera",
                     "the centre of the search region does not see the ground plane");
  cells_ = PlanHypothesisCells(camera, groundZ_, region_, options_.maxScaleChange);
  result_.hypothesisCells = static_cast<int>(cells_.size());
}

void Search::MeasureShapes() {
  // Each candidate at the region's centre, azimuth 0: its footprint's diagonal (with the shadow) and —
  // for the shape-adaptive search — its thickness and reach, measured on its object mask rendered at full
  // resolution or a level where it still spans 48 px.
  const Camera& camera = stage_.camera;
  const Vec2 centre(region_.x + 0.5 * (region_.width - 1), region_.y + 0.5 * (region_.height - 1));
  const Vec3 ground = *GroundPointAt(camera, groundZ_, centre);
  shapes_.assign(models_.size(), ShapeScale{});
  tbb::parallel_for(size_t(0), models_.size(), [&](size_t m) {
    const Placement candidate{models_[m].model.get(), ground, 0.0};
    const Scene scene = PlaceOnStage(stage_, {&candidate, 1});
    const cv::Rect footprint = ProjectedFootprint(scene, 0, false, 0);
    ShapeScale& s = shapes_[m];
    const double diameter = std::hypot(footprint.width, footprint.height);
    if (options_.pyramid && options_.shapeAdaptive) {
      // Measured at the level where the part spans 48–96 px (at most level 2): fine enough for the level
      // rule, which asks whether a feature spans minFeaturePx at level ≥ 1; the object only, no shadow.
      int level = 0;
      while (level < 2 && diameter / std::ldexp(1.0, level + 1) >= 48) ++level;
      ReferenceRequest rq;
      rq.stage = &stage_;
      rq.model = &ModelOf(static_cast<int>(m));
      rq.pose = Pose{ground, 0.0};
      rq.level = level;
      rq.margin_px = 2 << level;
      rq.includeShadow = false;
      rq.carried = carried_;
      const Reference ref = Render(rq);
      const double pixel = std::ldexp(1.0, level);
      s = MeasureShape(ref.objectMask, pixel,
                       Vec2((ref.origin_px.x - ref.rect.x) / pixel, (ref.origin_px.y - ref.rect.y) / pixel));
    }
    s.diameter_px = diameter;
  });
  for (const ShapeScale& s : shapes_) {
    maxDiameter_px_ = std::max(maxDiameter_px_, s.diameter_px);
    maxReach_px_ = std::max(maxReach_px_, s.reach_px);
  }
}

void Search::ChooseLevels() {
  // The coarsest level: the largest candidate still spans minObjectPx there — and, shape-adaptively, every
  // candidate's typical feature still spans minFeaturePx.
  const Camera& camera = stage_.camera;
  int level = 0, featureLevel = 0;
  if (options_.pyramid) {
    level = options_.coarsestLevel >= 0 ? options_.coarsestLevel : 0;
    if (options_.coarsestLevel < 0) level = LevelKeeping(maxDiameter_px_, options_.maxLevel, options_.minObjectPx);
    while (level > 0 && (camera.width() >> level) < 24) --level;
    featureLevel = level;
    if (options_.coarsestLevel < 0 && options_.shapeAdaptive) {
      const int sizeLevel = level;
      for (const ShapeScale& s : shapes_) {
        featureLevel = std::min(featureLevel, LevelKeeping(s.thickness_px, sizeLevel, options_.minFeaturePx));
        level = std::min(level, LevelKeeping(s.thickness_px, sizeLevel, options_.minLocaliseFeaturePx));
      }
    }
  }
  localiseLevel_ = level;
  coarsestLevel_ = featureLevel;
  result_.coarsestLevel = featureLevel;
  for (size_t m = 0; m < models_.size(); ++m) {
    TypePlan plan;
    plan.type = ModelOf(static_cast<int>(m)).name;
    plan.diameter_px = shapes_[m].diameter_px;
    plan.thickness_px = shapes_[m].thickness_px;
    plan.reach_px = shapes_[m].reach_px;
    plan.localiseStep_deg = CoarseStep(static_cast<int>(m), 1);
    plan.sweepStep_deg = CoarseStep(static_cast<int>(m), 2);
    result_.plans.push_back(plan);
  }
  pyramid_ = BuildPyramid(linear_, localiseLevel_ + 1);
  RenderFixedContent();
}

void Search::RenderFixedContent() {
  if (stage_.fixedObjects.empty()) return;
  const RenderOutput r = etalon::Render(PlaceOnStage(stage_));
  fixedShadowFull_ = (r.shadow > 0) & (r.id == 1);  // the ground the fixed content shades
  fixedFull_ = fixedShadowFull_ | (r.id > 1);       // ... and the fixed content itself
  if (cv::countNonZero(fixedFull_) == 0) {
    fixedFull_.release();
    fixedShadowFull_.release();
    return;
  }
  // Kept apart: SuppressInstance adds to fixedFull_ in place; VerifyInstances goes back to these.
  baseFixedFull_ = fixedFull_.clone();
  baseFixedShadowFull_ = fixedShadowFull_.clone();
  UpdateFixedLevels();
}

void Search::UpdateFixedLevels() {
  // Level k: a level pixel is the fixed content's when any of its 2^k × 2^k receptors is (errs on leaving
  // out).
  auto atLevel = [&](const cv::Mat& full, size_t k) -> cv::Mat {
    if (k == 0) return full.clone();
    const int s = 1 << k;
    cv::Mat f, down;
    full(cv::Rect(0, 0, (full.cols / s) * s, (full.rows / s) * s)).convertTo(f, CV_32F);
    cv::resize(f, down, pyramid_[k].size(), 0, 0, cv::INTER_AREA);
    return down > 0;
  };
  fixedShadow_.clear();
  photoSupport_.clear();
  for (size_t k = 0; k < pyramid_.size(); ++k) {
    fixedShadow_.push_back(atLevel(fixedShadowFull_, k));
    cv::Mat support;
    cv::bitwise_not(atLevel(fixedFull_, k), support);
    photoSupport_.push_back(support);
  }
}

const cv::Mat* Search::PhotoSupport(int level) const {
  return static_cast<size_t>(level) < photoSupport_.size() ? &photoSupport_[static_cast<size_t>(level)] : nullptr;
}

MatchSupport Search::SupportAt(int level) const {
  MatchSupport s;
  s.photo = PhotoSupport(level);
  if (options_.supportMargin_px >= 0)
    s.margin = options_.supportMargin_px + static_cast<int>(std::ceil(2.0 * std::ldexp(psfSigma_px_, -level)));
  return s;
}

void Search::MaskFixedShadow(Reference& ref, int level) const {
  if (conditions_.search.carryFixedContent) {
    ref.fixedMask.release();  // carried: the fixed content is the template's own (conditions.h)
    return;
  }
  if (fixedShadow_.empty() || ref.image.empty() || static_cast<size_t>(level) >= fixedShadow_.size()) return;
  const int s = 1 << level;
  const cv::Mat& fs = fixedShadow_[static_cast<size_t>(level)];
  const cv::Rect win(ref.rect.x / s, ref.rect.y / s, ref.image.cols, ref.image.rows);
  const cv::Rect in = win & cv::Rect(0, 0, fs.cols, fs.rows);
  if (in.empty()) return;
  cv::Mat add = cv::Mat::zeros(ref.image.size(), CV_8U);
  fs(in).copyTo(add(in - win.tl()));
  add.setTo(0, ref.objectMask);
  if (cv::countNonZero(add) == 0) return;
  if (ref.fixedMask.empty())
    ref.fixedMask = add;
  else
    ref.fixedMask |= add;
}

double Search::CoarseStep(int model, int pass) const {
  // Without the pyramid both passes sweep the azimuth step itself.
  if (!options_.pyramid) return 0.0;
  const double step = pass == 1 ? options_.localiseStep_deg : options_.sweepStep_deg;
  if (!options_.shapeAdaptive || step <= 0) return step;
  // A half step may turn the farthest feature by `turn` × its thickness: step = 2·turn·thickness/reach.
  const double turn = pass == 1 ? options_.localiseTurn : options_.sweepTurn;
  if (turn <= 0) return step;
  const double limit_deg = Degrees(2.0 * turn * shapes_[static_cast<size_t>(model)].TurnScale());
  return SnapAzimuthStep(std::min(step, limit_deg), conditions_.search.azimuthStep_deg);
}

Reference Search::Render(const ReferenceRequest& rq) {
  const auto t0 = Clock::now();
  Reference r = RenderReference(rq);
  MaskFixedShadow(r, rq.level);
  counters_.renderNs += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
  counters_.references += 1;
  counters_.rays += r.stats.primaryRays + r.stats.shadowRays;
  return r;
}

Reference Search::RenderAt(int model, const Pose& pose, int level, int samplesPerSide, bool skyTwin) {
  ReferenceRequest rq;
  rq.stage = &stage_;
  rq.skyTwin = skyTwin;
  rq.model = &ModelOf(model);
  rq.pose = pose;
  rq.level = level;
  rq.samplesPerSide = samplesPerSide;
  rq.psfSigma_px = psfSigma_px_;
  rq.margin_px = 3 << level;
  rq.carried = carried_;
  return Render(rq);
}

int Search::ClimbLevel() const {
  // The azimuth climb runs at level 1 where the part still spans ≥ 2·minObjectPx there (tens of pixels: a
  // fraction of a degree changes the score smoothly); a smaller part is climbed at full resolution, where a
  // level-1 reference of ten-odd pixels scores a pose by its aliasing as much as by its shape.
  return coarsestLevel_ > 0 && 0.5 * maxDiameter_px_ >= 2.0 * options_.minObjectPx ? 1 : 0;
}

bool Search::AzimuthFixed() const {
  const SearchSpec& s = conditions_.search;
  return !s.fullCircle && s.azimuthTo_deg - s.azimuthFrom_deg < 1e-9;
}

void Search::Conclude(std::vector<Candidate>& keep) const {
  // The joint decision over levels: finer levels weigh more (w = 2^−level).
  for (Candidate& c : keep) {
    double sumWeights = 0, sum = 0;
    const int n = static_cast<int>(c.levelScores.size());
    for (int i = 0; i < n; ++i) {
      const int level = coarsestLevel_ - i;
      const double w = std::ldexp(1.0, -std::max(level, 0));
      sumWeights += w;
      sum += w * c.levelScores[static_cast<size_t>(i)];
    }
    c.jointScore = sumWeights > 0 ? sum / sumWeights : c.score;
    c.azimuth_deg = FoldAzimuth(c.azimuth_deg, ModelOf(c.model).symmetry_deg);
    const auto g = GroundPointAt(stage_.camera, groundZ_, c.position_px);
    if (g) c.ground = *g;
  }
  std::stable_sort(keep.begin(), keep.end(),
                   [](const Candidate& a, const Candidate& b) { return a.jointScore > b.jointScore; });
}

void Search::Decide(const std::vector<Candidate>& keep) {
  result_.candidates = keep;
  if (keep.empty()) return;
  result_.best = keep[0];
  // The margin of the type decision: the best against the best candidate of another type.
  const auto other =
      std::find_if(keep.begin(), keep.end(), [&](const Candidate& c) { return c.model != keep[0].model; });
  if (other != keep.end()) {
    result_.runnerUp = *other;
    result_.margin = keep[0].jointScore - other->jointScore;
  }
}

void Search::FillTiming() {
  RecognitionTiming& t = result_.timing;
  t.render_ms = counters_.renderNs * 1e-6;
  t.correlate_ms = counters_.correlateNs * 1e-6;
  t.references = counters_.references;
  t.rays = counters_.rays;
  t.raysSavedByReuse = counters_.raysSaved;
  t.total_ms = Ms(start_, Clock::now());
}

}  // namespace etalon::search
