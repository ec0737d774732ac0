#include "etalon/bench/baselines.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "etalon/core/error.h"
#include "etalon/core/json_interop.h"
#include "etalon/pyramid/image_pyramid.h"
#include "etalon/pyramid/reference.h"
#include "etalon/recognition/correlation.h"
#include "etalon/recognition/photometry.h"
#include "etalon/recognition/psf.h"
#include "etalon/renderer/stage.h"

namespace etalon {
namespace {

constexpr double kPi = 3.14159265358979323846;

double WrapPi(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

// The photo's PSF as Recognize() takes it: given, else estimated (1 px when no edge is found).
double PhotoPsfSigma(const cv::Mat& photo, const Conditions& cond) {
  if (cond.psfSigma_px) return *cond.psfSigma_px;
  const PsfEstimate est = EstimatePsf(GreyInPhotoUnits(photo));
  return est.edgeFound ? est.psf.sigma_px : 1.0;
}

// Resizes a template by `scale` (area averaging when shrinking); its origin moves with it (pixel centres
// at integer coordinates: x' = (x + ½)·s − ½).
BankTemplate Scaled(const BankTemplate& t, double scale) {
  BankTemplate s = t;
  const int w = std::max(4, static_cast<int>(std::lround(t.image.cols * scale)));
  const int h = std::max(4, static_cast<int>(std::lround(t.image.rows * scale)));
  const double sx = double(w) / t.image.cols, sy = double(h) / t.image.rows;
  cv::resize(t.image, s.image, cv::Size(w, h), 0, 0, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  s.origin_px = Vec2((t.origin_px.x + 0.5) * sx - 0.5, (t.origin_px.y + 0.5) * sy - 0.5);
  return s;
}

struct TemplateMatch {
  int templ = -1;
  double score = -1;
  Vec2 topLeft{0.0};  // full-resolution pixels
};

}  // namespace

int CoarseLevelFor(double diag_px, int imageWidth, int maxLevel, int minObjectPx) {
  int L = 0;
  while (L < maxLevel && diag_px / std::ldexp(1.0, L + 1) >= minObjectPx) ++L;
  while (L > 0 && (imageWidth >> L) < 24) --L;
  return L;
}

double FootprintDiagonalPx(const Stage& stage, const Model& model, const Vec3& ground) {
  const Placement candidate{&model, ground, 0.0};
  const Scene sc = PlaceOnStage(stage, {&candidate, 1});
  const cv::Rect fp = ProjectedFootprint(sc, 0, false, 0);
  return std::hypot(fp.width, fp.height);
}

Vec3 SearchCentreGround(const Conditions& cond) {
  const SceneDescription& sd = cond.scene;
  if (!sd.ground) throw InputError(sd.file, "ground", "recognition needs a ground plane: objects stand on it");
  const Camera camera(sd.camera);
  const cv::Rect region = cond.search.region.value_or(cv::Rect(0, 0, camera.width(), camera.height()));
  const Vec2 centre(region.x + 0.5 * (region.width - 1), region.y + 0.5 * (region.height - 1));
  const auto g = GroundPointAt(camera, sd.ground->height, centre);
  if (!g) throw InputError(sd.file, "camera", "the centre of the search region does not see the ground plane");
  return *g;
}

double ImageAngleOfAzimuth(const Camera& camera, const Vec3& ground, double azimuth_deg, double length_m) {
  const double a = Radians(azimuth_deg);
  const auto p0 = camera.Project(ground);
  const auto p1 = camera.Project(ground + length_m * Vec3(std::cos(a), std::sin(a), 0.0));
  if (!p0 || !p1) return 0.0;
  return std::atan2(p1->y - p0->y, p1->x - p0->x);
}

cv::Mat RotateAbout(const cv::Mat& image, const cv::Mat& mask, double angle_rad, Vec2& centre, int margin) {
  // A canvas large enough for any rotation about `centre`: twice the farthest corner distance.
  double r = 0;
  for (double x : {0.0, double(image.cols)})
    for (double y : {0.0, double(image.rows)}) r = std::max(r, std::hypot(x - centre.x, y - centre.y));
  const int side = 2 * static_cast<int>(std::ceil(r)) + 3;
  const double cx = 0.5 * (side - 1), cy = 0.5 * (side - 1);
  // Affine map source → canvas: rotate about `centre`, then move `centre` to the canvas centre.
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  cv::Mat M =
      (cv::Mat_<double>(2, 3) << c, -s, cx - (c * centre.x - s * centre.y), s, c, cy - (s * centre.x + c * centre.y));
  cv::Mat out, outMask;
  cv::warpAffine(image, out, M, cv::Size(side, side), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::Rect crop(0, 0, side, side);
  if (!mask.empty()) {
    cv::warpAffine(mask, outMask, M, cv::Size(side, side), cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
    const cv::Rect box = cv::boundingRect(outMask);
    if (box.area() > 0)
      crop = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) & crop;
  }
  centre = Vec2(cx - crop.x, cy - crop.y);
  return out(crop).clone();
}

std::vector<double> SweepAzimuths(double symmetry_deg, double step_deg) {
  if (symmetry_deg <= 0.0) return {0.0};
  const double period = std::min(360.0, symmetry_deg);
  std::vector<double> a;
  for (int i = 0; i * step_deg < period - 1e-9; ++i) a.push_back(i * step_deg);
  return a;
}

RecognitionResult SearchTemplates(const cv::Mat& linear, const std::vector<BankTemplate>& templates,
                                  const std::vector<LoadedModel>& models, const TemplateSearchOptions& opt) {
  const int L = std::max(0, opt.coarseLevel);
  const double s = std::ldexp(1.0, L);
  const std::vector<cv::Mat> pyr = BuildPyramid(linear, L + 1);
  const cv::Mat& coarse = pyr[static_cast<size_t>(L)];

  // 1. Every template over the whole coarse level: its two best placements.
  std::vector<std::vector<TemplateMatch>> found(templates.size());
  tbb::parallel_for(size_t(0), templates.size(), [&](size_t i) {
    const cv::Mat& t = templates[i].image;
    const int w = static_cast<int>(std::lround(t.cols / s)), h = static_cast<int>(std::lround(t.rows / s));
    if (w < 4 || h < 4 || w > coarse.cols || h > coarse.rows) return;
    cv::Mat tc;
    cv::resize(t, tc, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    const cv::Mat corr = CorrelateNormed(coarse, tc);
    if (corr.empty()) return;
    for (const Peak& p : FindPeaks(corr, 2, 3))
      found[i].push_back({static_cast<int>(i), p.score, Vec2(p.at.x * s, p.at.y * s)});
  });
  std::vector<TemplateMatch> pool;
  for (const auto& f : found) pool.insert(pool.end(), f.begin(), f.end());
  std::stable_sort(pool.begin(), pool.end(),
                   [](const TemplateMatch& a, const TemplateMatch& b) { return a.score > b.score; });

  // 2. Each type's best placement, then the next best up to `keep`.
  std::vector<TemplateMatch> keep;
  for (size_t m = 0; m < models.size(); ++m)
    for (const TemplateMatch& p : pool)
      if (templates[static_cast<size_t>(p.templ)].model == static_cast<int>(m)) {
        keep.push_back(p);
        break;
      }
  for (const TemplateMatch& p : pool) {
    if (static_cast<int>(keep.size()) >= std::max(opt.keep, static_cast<int>(models.size()))) break;
    bool dup = false;
    for (const TemplateMatch& k : keep) dup = dup || (k.templ == p.templ && glm::length(k.topLeft - p.topLeft) < 2 * s);
    if (!dup) keep.push_back(p);
  }

  // 3. Full resolution, around the coarse position.
  tbb::parallel_for(size_t(0), keep.size(), [&](size_t i) {
    TemplateMatch& p = keep[i];
    const cv::Mat& t = templates[static_cast<size_t>(p.templ)].image;
    const int r = static_cast<int>(std::ceil(2 * s)) + 2;
    const cv::Rect want(static_cast<int>(std::floor(p.topLeft.x)) - r, static_cast<int>(std::floor(p.topLeft.y)) - r,
                        t.cols + 2 * r, t.rows + 2 * r);
    const cv::Rect win = want & cv::Rect(0, 0, linear.cols, linear.rows);
    if (win.width < t.cols || win.height < t.rows) return;
    const cv::Mat corr = CorrelateNormed(linear(win), t);
    if (corr.empty()) return;
    const std::vector<Peak> pk = FindPeaks(corr, 1, 3);
    if (pk.empty()) return;
    p.score = pk[0].score;
    p.topLeft = Vec2(win.x + pk[0].at.x, win.y + pk[0].at.y);
  });
  std::stable_sort(keep.begin(), keep.end(),
                   [](const TemplateMatch& a, const TemplateMatch& b) { return a.score > b.score; });

  RecognitionResult res;
  res.coarsestLevel = L;
  for (const TemplateMatch& p : keep) {
    const BankTemplate& t = templates[static_cast<size_t>(p.templ)];
    Candidate c;
    c.model = t.model;
    c.type = models[static_cast<size_t>(t.model)].model->name;
    c.azimuth_deg = FoldAzimuth(t.azimuth_deg, models[static_cast<size_t>(t.model)].model->symmetry_deg);
    c.position_px = p.topLeft + t.origin_px;
    c.score = c.jointScore = p.score;
    c.levelScores = {p.score};
    res.candidates.push_back(c);
  }
  if (!res.candidates.empty()) {
    res.best = res.candidates[0];
    res.detected = res.best.score >= opt.detectThreshold;
  }
  return res;
}

FixedBank::FixedBank(const std::vector<LoadedModel>& models, double step_deg) {
  const auto t0 = std::chrono::steady_clock::now();
  // The bank's camera looks straight down from a height at which the largest model spans ~80 of 256 px.
  double diag_m = 0;
  for (const LoadedModel& m : models) diag_m = std::max(diag_m, glm::length(m.model->bounds.Diagonal()));
  constexpr int kSide = 256;
  constexpr double kHfov_deg = 20;
  const double height = diag_m * kSide / (80.0 * 2.0 * std::tan(Radians(0.5 * kHfov_deg)));
  const nlohmann::json j = {{"camera",
                             {{"position", {0.0, 0.0, height}},
                              {"look_at", {0.0, 0.0, 0.0}},
                              {"up", {0.0, 1.0, 0.0}},
                              {"width", kSide},
                              {"height", kSide},
                              {"hfov_deg", kHfov_deg}}},
                            {"sun", {{"azimuth_deg", 180.0}, {"elevation_deg", 45.0}}},
                            {"sky", {{"diffuse_ratio", 0.25}}},
                            {"atmosphere", {{"tau0", 0.3}}},
                            {"ground", {{"height", 0.0}, {"albedo", 0.35}}}};
  const Conditions bank = ParseConditions(ReadJson(j, "fixed bank (etalon bench)", ""));
  const Stage bankStage = BuildStage(bank.scene);
  const Camera& camera = bankStage.camera;
  const Vec3 origin(0.0);
  heading_rad_ = ImageAngleOfAzimuth(camera, origin, 0.0, 0.25 * diag_m);
  bankSense_ = WrapPi(ImageAngleOfAzimuth(camera, origin, 90.0, 0.25 * diag_m) - heading_rad_) >= 0 ? 1.0 : -1.0;
  struct Job {
    int model;
    double azimuth;
  };
  std::vector<Job> jobs;
  for (size_t m = 0; m < models.size(); ++m) {
    diagPx_.push_back(FootprintDiagonalPx(bankStage, *models[m].model, origin));
    for (double a : SweepAzimuths(models[m].model->symmetry_deg, step_deg)) jobs.push_back({static_cast<int>(m), a});
  }
  entries_.resize(jobs.size());
  tbb::parallel_for(size_t(0), jobs.size(), [&](size_t i) {
    ReferenceRequest rq;
    rq.stage = &bankStage;
    rq.model = models[static_cast<size_t>(jobs[i].model)].model.get();
    rq.pose = Pose{origin, jobs[i].azimuth};
    rq.samplesPerSide = 2;
    rq.psfSigma_px = 1.0;  // a fixed, typical blur: the bank does not know the photo's
    const Reference r = RenderReference(rq);
    entries_[i] = {jobs[i].model, jobs[i].azimuth, r.image, r.origin_px - Vec2(r.rect.x, r.rect.y)};
  });
  buildMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

RecognitionResult FixedBank::Recognize(const cv::Mat& photo, int bitDepth, const Conditions& cond,
                                       const std::vector<LoadedModel>& models, double detectThreshold) const {
  const cv::Mat linear = LinearLuminance(photo, bitDepth, cond.response);
  const Stage stage = BuildStage(cond.scene);
  const Camera& camera = stage.camera;
  const Vec3 g = SearchCentreGround(cond);
  // Only the geometry the stored-image approach can use: the expected size at the search centre and the
  // camera's heading (a bank template of azimuth a_b stands for the world azimuth that shows the same
  // image angle in the photo).
  std::vector<double> scale(models.size());
  double maxDiag = 0;
  for (size_t m = 0; m < models.size(); ++m) {
    const double d = FootprintDiagonalPx(stage, *models[m].model, g);
    scale[m] = diagPx_[m] > 0 ? d / diagPx_[m] : 1.0;
    maxDiag = std::max(maxDiag, d);
  }
  double diag_m = 0;
  for (const LoadedModel& m : models) diag_m = std::max(diag_m, glm::length(m.model->bounds.Diagonal()));
  const double heading = ImageAngleOfAzimuth(camera, g, 0.0, 0.25 * diag_m);
  const double turn = WrapPi(ImageAngleOfAzimuth(camera, g, 90.0, 0.25 * diag_m) - heading);
  const double sense = turn >= 0 ? 1.0 : -1.0;  // +1: image angle grows with the azimuth
  std::vector<BankTemplate> templates(entries_.size());
  tbb::parallel_for(size_t(0), entries_.size(), [&](size_t i) {
    const BankTemplate& e = entries_[i];
    templates[i] = Scaled(e, scale[static_cast<size_t>(e.model)]);
    // The bank shows the model's x-axis at heading_rad_ + bankSense_·a_b; the photo shows world azimuth a
    // at heading + sense·a. Equal image angles give the world azimuth the template stands for.
    const double imageAngle = heading_rad_ + bankSense_ * Radians(e.azimuth_deg);
    templates[i].azimuth_deg = Degrees(WrapPi(imageAngle - heading) / sense);
  });
  TemplateSearchOptions so;
  so.coarseLevel = CoarseLevelFor(maxDiag, linear.cols);
  so.detectThreshold = detectThreshold;
  return SearchTemplates(linear, templates, models, so);
}

RecognitionResult RecognizeRotated2D(const cv::Mat& photo, int bitDepth, const Conditions& cond,
                                     const std::vector<LoadedModel>& models, double detectThreshold) {
  const cv::Mat linear = LinearLuminance(photo, bitDepth, cond.response);
  const double psf = PhotoPsfSigma(photo, cond);
  const Stage stage = BuildStage(cond.scene);
  const Camera& camera = stage.camera;
  const Vec3 g = SearchCentreGround(cond);
  // One adaptive reference per type at azimuth 0 (the photo's sun, sky, camera and PSF) …
  std::vector<Reference> refs(models.size());
  tbb::parallel_for(size_t(0), models.size(), [&](size_t m) {
    ReferenceRequest rq;
    rq.stage = &stage;
    rq.model = models[m].model.get();
    rq.pose = Pose{g, 0.0};
    rq.psfSigma_px = psf;
    refs[m] = RenderReference(rq);
  });
  // … rotated in the image plane by the angle through which the azimuth turns the model's x-axis there.
  struct Job {
    int model;
    double azimuth;
  };
  std::vector<Job> jobs;
  double maxDiag = 0;
  for (size_t m = 0; m < models.size(); ++m) {
    if (!refs[m].visible || refs[m].image.empty()) continue;
    maxDiag = std::max(maxDiag, std::hypot(refs[m].rect.width, refs[m].rect.height));
    const double step = cond.search.azimuthStep_deg > 0 ? cond.search.azimuthStep_deg : 5.0;
    for (double a : SweepAzimuths(models[m].model->symmetry_deg, step)) jobs.push_back({static_cast<int>(m), a});
  }
  std::vector<BankTemplate> templates(jobs.size());
  tbb::parallel_for(size_t(0), jobs.size(), [&](size_t i) {
    const size_t m = static_cast<size_t>(jobs[i].model);
    const Reference& r = refs[m];
    const double len = 0.25 * glm::length(models[m].model->bounds.Diagonal());
    const double angle =
        WrapPi(ImageAngleOfAzimuth(camera, g, jobs[i].azimuth, len) - ImageAngleOfAzimuth(camera, g, 0.0, len));
    Vec2 centre = r.origin_px - Vec2(r.rect.x, r.rect.y);
    cv::Mat img = RotateAbout(r.image, r.mask, angle, centre, 3);
    templates[i] = {jobs[i].model, jobs[i].azimuth, img, centre};
  });
  TemplateSearchOptions so;
  so.coarseLevel = CoarseLevelFor(maxDiag, linear.cols);
  so.detectThreshold = detectThreshold;
  return SearchTemplates(linear, templates, models, so);
}

}  // namespace etalon
