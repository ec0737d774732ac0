#include "etalon/recognition/recognizer.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "etalon/core/error.h"
#include "etalon/core/image_io.h"
#include "etalon/pyramid/image_pyramid.h"
#include "etalon/pyramid/reference.h"
#include "etalon/pyramid/reference_synthesis.h"
#include "etalon/recognition/correlation.h"
#include "etalon/recognition/photometry.h"
#include "etalon/recognition/psf.h"
#include "etalon/renderer/stage.h"

namespace etalon {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// Thread-summed time of the two kinds of work, in nanoseconds.
struct Accumulators {
  std::atomic<std::int64_t> renderNs{0}, correlateNs{0}, references{0}, rays{0}, raysSaved{0};
};

struct Match {
  double score = 0;
  Vec2 origin_px{0.0};
};

// Correlates a level-`level` reference with the photo's level for every placement whose model origin
// falls inside `originRegion` (full-res px) and returns the best `maxPeaks` placements.
std::vector<Match> MatchReference(const Reference& ref, const cv::Mat& photoLevel, int level,
                                  const cv::Rect2d& originRegion, int maxPeaks, Accumulators& acc,
                                  cv::Mat* corrOut = nullptr) {
  std::vector<Match> out;
  if (!ref.visible || ref.image.empty()) return out;
  const auto t0 = Clock::now();
  const double s = std::ldexp(1.0, level);
  Vec2 d = ref.origin_px - Vec2(ref.rect.x, ref.rect.y);  // origin relative to the template's corner
  // Template top-left (level px) for the region's extreme origins.
  int u0 = static_cast<int>(std::floor((originRegion.x - d.x) / s));
  int v0 = static_cast<int>(std::floor((originRegion.y - d.y) / s));
  int u1 = static_cast<int>(std::ceil((originRegion.x + originRegion.width - d.x) / s));
  int v1 = static_cast<int>(std::ceil((originRegion.y + originRegion.height - d.y) / s));
  // The whole template is correlated wherever it fits in the photo. Placements that would push it over
  // the photo's border are searched with a cut template, the part that stays inside: a part near the
  // border is still found, also when its shadow runs out of the image. Each side is cut by what the
  // region's extreme placement needs, but never so far that the template loses more than 40 % of the
  // object itself (the object, not object ∪ shadow: a low sun's shadow can be several times the object's
  // area). The cut template only adds placements the whole one cannot reach, so it never replaces the
  // whole template's shadow evidence where that fits.
  const int W = photoLevel.cols, H = photoLevel.rows;
  const cv::Rect whole(0, 0, ref.image.cols, ref.image.rows);
  cv::Rect keep = whole;
  const cv::Mat& body = ref.objectMask.empty() ? ref.mask : ref.objectMask;
  const double bodyNeed = 0.6 * cv::countNonZero(body);
  // The largest cut ≤ need (in steps of at most 1/16 of it) that keeps enough of the object.
  auto largestCut = [&](int need, int extent, auto&& cutRect) {
    int cut = std::clamp(need, 0, extent - 4);
    const int step = std::max(1, cut / 16);
    while (cut > 0 && cv::countNonZero(body(cutRect(cut))) < bodyNeed) cut = std::max(0, cut - step);
    return cut;
  };
  const int cutL =
      largestCut(-u0, keep.width, [&](int c) { return cv::Rect(keep.x + c, keep.y, keep.width - c, keep.height); });
  keep.x += cutL;
  keep.width -= cutL;
  const int cutT =
      largestCut(-v0, keep.height, [&](int c) { return cv::Rect(keep.x, keep.y + c, keep.width, keep.height - c); });
  keep.y += cutT;
  keep.height -= cutT;
  keep.width -= largestCut(u1 + cutL + keep.width - W, keep.width,
                           [&](int c) { return cv::Rect(keep.x, keep.y, keep.width - c, keep.height); });
  keep.height -= largestCut(v1 + cutT + keep.height - H, keep.height,
                            [&](int c) { return cv::Rect(keep.x, keep.y, keep.width, keep.height - c); });

  cv::Rect2d reach;  // the origins the whole template reaches (full-res px)
  bool haveReach = false;
  // Correlates the template window `k` for the region's placements; `addOnly`: keep only the peaks
  // outside `reach`.
  auto correlate = [&](const cv::Rect& k, bool addOnly) {
    const int dx = k.x - whole.x, dy = k.y - whole.y;
    const Vec2 dk = d - Vec2(dx * s, dy * s);
    const cv::Mat templ = ref.image(k);
    const cv::Rect want(u0 + dx, v0 + dy, u1 - u0 + templ.cols, v1 - v0 + templ.rows);
    const cv::Rect search = want & cv::Rect(0, 0, W, H);
    if (search.width < templ.cols || search.height < templ.rows) return;
    const cv::Mat corr = CorrelateNormed(photoLevel(search), templ);
    if (corr.empty()) return;
    if (corrOut && corrOut->empty()) *corrOut = corr;
    const Vec2 first = Vec2(search.x * s, search.y * s) + dk;
    if (!addOnly) {
      reach = cv::Rect2d(first.x - 0.5 * s, first.y - 0.5 * s, corr.cols * s, corr.rows * s);
      haveReach = true;
    }
    for (const Peak& p : FindPeaks(corr, maxPeaks + (addOnly ? 4 : 0), 3)) {
      Match m;
      m.score = p.score;
      m.origin_px = Vec2((search.x + p.at.x) * s, (search.y + p.at.y) * s) + dk;
      if (addOnly && haveReach && reach.contains(cv::Point2d(m.origin_px.x, m.origin_px.y))) continue;
      out.push_back(m);
    }
  };
  correlate(whole, false);
  if (keep != whole) correlate(keep, true);
  std::stable_sort(out.begin(), out.end(), [](const Match& a, const Match& b) { return a.score > b.score; });
  if (static_cast<int>(out.size()) > maxPeaks) out.resize(static_cast<size_t>(maxPeaks));
  acc.correlateNs += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
  return out;
}

struct Sweep {
  std::vector<double> azimuths;
};

Sweep AzimuthSweep(const SearchSpec& s, double symmetry_deg) {
  Sweep sw;
  if (symmetry_deg <= 0.0) {  // a body of revolution: its azimuth is undefined, one reference suffices
    sw.azimuths.push_back(0.0);
    return sw;
  }
  const double period = std::min(360.0, symmetry_deg);
  double from = s.azimuthFrom_deg, to = s.azimuthTo_deg;
  if (s.fullCircle || to - from >= period) {
    from = 0;
    to = period - 1e-9;
  }
  if (to - from < 1e-9) {
    sw.azimuths.push_back(from);
    return sw;
  }
  const int n = std::max(1, static_cast<int>(std::floor((to - from) / s.azimuthStep_deg + 1e-9)) + 1);
  for (int i = 0; i < n; ++i) sw.azimuths.push_back(from + i * s.azimuthStep_deg);
  return sw;
}

// The search spec of a coarse pass: its step is coarseStep_deg, but at least the azimuth step and at most
// half the swept range (a restricted range still gets two ends); 0 keeps the azimuth step.
SearchSpec CoarseSpec(const SearchSpec& s, double symmetry_deg, double coarseStep_deg) {
  SearchSpec c = s;
  const double period = symmetry_deg > 0 ? std::min(360.0, symmetry_deg) : 360.0;
  const double range = s.fullCircle ? period : std::min(period, s.azimuthTo_deg - s.azimuthFrom_deg);
  c.azimuthStep_deg = std::max(s.azimuthStep_deg, std::min(coarseStep_deg, 0.5 * range));
  return c;
}

}  // namespace

std::optional<Vec3> GroundPointAt(const Camera& camera, double groundHeight, const Vec2& px) {
  const Ray r = camera.PrimaryRay(px.x, px.y);
  if (!(r.d.z < 0.0) || !(r.o.z > groundHeight)) return std::nullopt;
  const double t = (groundHeight - r.o.z) / r.d.z;
  return r.At(t);
}

double FoldAzimuth(double a, double sym) {
  if (sym <= 0.0) return 0.0;
  const double p = std::min(360.0, sym);
  double f = std::fmod(a, p);
  if (f < 0) f += p;
  if (f >= p) f = 0;
  return f;
}

double AzimuthError(double a, double b, double sym) {
  if (sym <= 0.0) return 0.0;
  const double p = std::min(360.0, sym);
  double d = std::fmod(std::fabs(a - b), p);
  return std::min(d, p - d);
}

RecognitionResult Recognize(const cv::Mat& photo, int bitDepth, const Conditions& cond,
                            const std::vector<LoadedModel>& models, const RecognizeOptions& opt) {
  const auto tStart = Clock::now();
  RecognitionResult res;
  Accumulators acc;
  if (models.empty()) throw InputError("", "--models", "no candidate models given");
  const SceneDescription& sd = cond.scene;
  if (photo.cols != sd.camera.width || photo.rows != sd.camera.height)
    throw InputError(sd.file, "camera",
                     fmt::format("the photo is {}x{} but the camera is {}x{}", photo.cols, photo.rows, sd.camera.width,
                                 sd.camera.height));
  if (!sd.ground) throw InputError(sd.file, "ground", "recognition needs a ground plane: objects stand on it");
  // The photo's stage — camera, lighting with its sky table, ground, settings — built once and shared by
  // every reference (placing a candidate on it is the per-reference step).
  const Stage stage = BuildStage(sd);
  const Camera& camera = stage.camera;
  const double groundZ = sd.ground->height;

  // 1. Photometry: linear luminance, the domain the references are rendered in.
  const cv::Mat linear = LinearLuminance(photo, bitDepth, cond.response);

  // 2. The photo's optical quality (§6.2.4): a given PSF overrides the estimate.
  const auto tPsf = Clock::now();
  {
    const PsfEstimate est = EstimatePsf(GreyInPhotoUnits(photo));
    res.noiseSigma = est.noise_sigma;
    if (cond.psfSigma_px) {
      res.psfSigma_px = *cond.psfSigma_px;
    } else {
      res.psfEstimated = true;
      res.psfSigma_px = est.edge_found ? est.psf.sigma_px : 1.0;
    }
  }
  res.timing.psf_ms = Ms(tPsf, Clock::now());
  const double psfSigma = opt.psfAdaptation ? res.psfSigma_px : 0.0;

  // 3. The search region and the first ground hypothesis at its centre.
  const cv::Rect region = cond.search.region.value_or(cv::Rect(0, 0, camera.width(), camera.height()));
  const Vec2 centre(region.x + 0.5 * (region.width - 1), region.y + 0.5 * (region.height - 1));
  const auto p0 = GroundPointAt(camera, groundZ, centre);
  if (!p0)
    throw InputError(sd.file, cond.search.region ? "search.region" : "camera",
                     "the centre of the search region does not see the ground plane");

  // 4. Hypothesis cells (perspective): the region is split until, inside each cell, the ground's
  // distance from the camera (the object's scale) varies less than maxScaleChange.
  auto rangeAt = [&](double x, double y) -> double {
    auto g = GroundPointAt(camera, groundZ, Vec2(x, y));
    return g ? glm::length(*g - camera.position()) : kInf;
  };
  // Cell (cx, cy) of an n×n split of the search region.
  auto cellRect = [&](int n, int cx, int cy) {
    const double x0 = region.x + region.width * cx / double(n), x1 = region.x + region.width * (cx + 1) / double(n);
    const double y0 = region.y + region.height * cy / double(n), y1 = region.y + region.height * (cy + 1) / double(n);
    return cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
  };
  int cellsPerSide = 1;
  for (; cellsPerSide < 4; ++cellsPerSide) {
    double worst = 0;
    for (int cy = 0; cy < cellsPerSide; ++cy)
      for (int cx = 0; cx < cellsPerSide; ++cx) {
        const cv::Rect2d c = cellRect(cellsPerSide, cx, cy);
        const double rc = rangeAt(c.x + 0.5 * c.width, c.y + 0.5 * c.height);
        for (double x : {c.x, c.x + c.width})
          for (double y : {c.y, c.y + c.height}) worst = std::max(worst, std::fabs(rangeAt(x, y) / rc - 1.0));
      }
    if (worst <= opt.maxScaleChange) break;
  }
  struct Cell {
    cv::Rect2d rect;
    Vec3 ground;
  };
  std::vector<Cell> cells;
  for (int cy = 0; cy < cellsPerSide; ++cy)
    for (int cx = 0; cx < cellsPerSide; ++cx) {
      const cv::Rect2d c = cellRect(cellsPerSide, cx, cy);
      auto g = GroundPointAt(camera, groundZ, Vec2(c.x + 0.5 * c.width, c.y + 0.5 * c.height));
      if (g) cells.push_back({c, *g});
    }
  res.hypothesisCells = static_cast<int>(cells.size());

  // 5. The coarsest level: the largest candidate still spans minObjectPx there.
  double maxDiamPx = 0;  // the largest candidate's image diagonal at the first hypothesis
  for (const LoadedModel& m : models) {
    const Placement candidate{m.model.get(), *p0, 0.0};
    const Scene sc = PlaceOnStage(stage, {&candidate, 1});
    const cv::Rect fp = ProjectedFootprint(sc, 0, false, 0);
    maxDiamPx = std::max(maxDiamPx, std::hypot(fp.width, fp.height));
  }
  const double maxDiam = maxDiamPx;
  int L = 0;
  if (opt.pyramid) {
    L = opt.coarsestLevel >= 0 ? opt.coarsestLevel : 0;
    if (opt.coarsestLevel < 0)
      while (L < opt.maxLevel && maxDiam / std::ldexp(1.0, L + 1) >= opt.minObjectPx) ++L;
    while (L > 0 && (camera.width() >> L) < 24) --L;
  }
  res.coarsestLevel = L;
  const std::vector<cv::Mat> pyr = BuildPyramid(linear, L + 1);

  auto render = [&](int model, const Pose& pose, int level, int spp) {
    const auto t0 = Clock::now();
    ReferenceRequest rq;
    rq.stage = &stage;
    rq.model = models[static_cast<size_t>(model)].model.get();
    rq.pose = pose;
    rq.level = level;
    rq.samplesPerSide = spp;
    rq.psfSigma_px = psfSigma;
    rq.margin_px = 3 << level;
    Reference r = RenderReference(rq);
    acc.renderNs += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
    acc.references += 1;
    acc.rays += r.stats.primaryRays + r.stats.shadowRays;
    return r;
  };
  std::mutex dumpMutex;
  const auto tSweep = Clock::now();

  // 6. Coarse sweep over types × azimuths × hypothesis cells (§6.2.2: rotate the model, not the image).
  auto runSweep = [&](const std::vector<Cell>& cs, int pass, double coarseStep_deg) {
    struct Task {
      int model;
      double azimuth;
      int cell;
    };
    std::vector<Task> tasks;
    for (size_t m = 0; m < models.size(); ++m)
      for (double a : AzimuthSweep(CoarseSpec(cond.search, models[m].model->symmetry_deg, coarseStep_deg),
                                   models[m].model->symmetry_deg)
                          .azimuths)
        for (size_t c = 0; c < cs.size(); ++c) tasks.push_back({static_cast<int>(m), a, static_cast<int>(c)});
    std::vector<std::vector<Match>> taskMatches(tasks.size());
    tbb::parallel_for(size_t(0), tasks.size(), [&](size_t i) {
      const Task& t = tasks[i];
      const Reference ref = render(t.model, Pose{cs[static_cast<size_t>(t.cell)].ground, t.azimuth}, L, 1);
      cv::Mat corr;
      taskMatches[i] = MatchReference(ref, pyr[static_cast<size_t>(L)], L, cs[static_cast<size_t>(t.cell)].rect, 2, acc,
                                      opt.dumpDir.empty() ? nullptr : &corr);
      if (!opt.dumpDir.empty() && !corr.empty()) {
        std::lock_guard<std::mutex> lock(dumpMutex);
        WriteImage(fmt::format("{}/corr_pass{}_L{}_{}_az{:05.1f}_cell{}.exr", opt.dumpDir, pass, L,
                               models[static_cast<size_t>(t.model)].model->name, t.azimuth, t.cell),
                   corr);
      }
    });
    // Candidates: the best placements of all references (task order is fixed, so the result does not
    // depend on scheduling).
    std::vector<Candidate> out;
    for (size_t i = 0; i < tasks.size(); ++i)
      for (const Match& m : taskMatches[i]) {
        Candidate c;
        c.model = tasks[i].model;
        c.type = models[static_cast<size_t>(c.model)].model->name;
        c.azimuth_deg = tasks[i].azimuth;
        c.position_px = m.origin_px;
        c.score = m.score;
        out.push_back(c);
      }
    std::stable_sort(out.begin(), out.end(), [](const Candidate& x, const Candidate& y) { return x.score > y.score; });
    return out;
  };
  // The first pass only localises: it sweeps in localiseStep_deg (a coarse level cannot resolve a 5° step
  // of a part a few tens of pixels wide anyway); the second pass sweeps in sweepStep_deg at the places found.
  const bool localiseCoarsely = opt.pyramid && opt.localiseStep_deg > cond.search.azimuthStep_deg;
  std::vector<Candidate> pool = runSweep(cells, 1, opt.pyramid ? opt.localiseStep_deg : 0.0);

  // Second pass (re-render at the found ground position): the appearance of a part depends on where it
  // stands — perspective changes its scale and the side it shows. The first pass localises; the sweep
  // is repeated with hypotheses at the best distinct places found, if they are seen from a direction
  // noticeably different from the first pass's hypothesis.
  {
    std::vector<Cell> second;
    const double objectPx = std::max(8.0, 0.5 * maxDiamPx);
    for (const Candidate& c : pool) {
      if (second.size() >= 2) break;
      // A second place is only worth a full sweep when it competes with the best one.
      if (!second.empty() && c.score < pool[0].score - opt.secondPlaceMargin) break;
      bool near = false;
      for (const Cell& s2 : second)
        near = near || glm::length(Vec2(s2.rect.x + 0.5 * s2.rect.width, s2.rect.y + 0.5 * s2.rect.height) -
                                   c.position_px) < objectPx;
      if (near) continue;
      const auto g = GroundPointAt(camera, groundZ, c.position_px);
      if (!g) continue;
      const double r = 0.5 * objectPx + 3.0 * std::ldexp(1.0, L);
      second.push_back({cv::Rect2d(c.position_px.x - r, c.position_px.y - r, 2 * r, 2 * r) & cv::Rect2d(region), *g});
    }
    bool differs = false;
    for (const Cell& s2 : second) {
      const Vec3 dNew = glm::normalize(s2.ground - camera.position());
      double best = 180;
      for (const Cell& c1 : cells)
        best = std::min(
            best,
            Degrees(std::acos(std::clamp(glm::dot(dNew, glm::normalize(c1.ground - camera.position())), -1.0, 1.0))));
      differs = differs || best > opt.reSweepAngle_deg;
    }
    if ((differs || localiseCoarsely) && !second.empty()) {
      std::vector<Candidate> p2 = runSweep(second, 2, opt.pyramid ? opt.sweepStep_deg : 0.0);
      pool.insert(pool.end(), p2.begin(), p2.end());
      res.secondPass = true;
    }
  }
  res.timing.sweep_ms = Ms(tSweep, Clock::now());
  const auto tRefine = Clock::now();
  for (Candidate& c : pool) c.levelScores = {c.score};
  std::stable_sort(pool.begin(), pool.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  // Keep every type's best placement (a coarse level cannot yet tell similar types apart), then fill up
  // to top-K with the next best; near-duplicates (same type, azimuth and place) add nothing.
  std::vector<Candidate> keep;
  auto isDup = [&](const Candidate& c) {
    for (const Candidate& k : keep)
      if (k.model == c.model && AzimuthError(k.azimuth_deg, c.azimuth_deg, 360) < 1e-6 &&
          glm::length(k.position_px - c.position_px) < std::ldexp(2.0, L))
        return true;
    return false;
  };
  for (size_t m = 0; m < models.size(); ++m) {
    int taken = 0;
    for (const Candidate& c : pool)
      if (c.model == static_cast<int>(m) && !isDup(c)) {
        bool sameAzimuth = false;
        for (const Candidate& k : keep)
          sameAzimuth = sameAzimuth || (k.model == c.model && AzimuthError(k.azimuth_deg, c.azimuth_deg, 360) < 1e-6);
        if (sameAzimuth) continue;
        keep.push_back(c);
        if (++taken >= opt.perType) break;
      }
  }
  for (const Candidate& c : pool) {
    if (static_cast<int>(keep.size()) >= opt.topK + opt.perType * static_cast<int>(models.size())) break;
    if (!isDup(c)) keep.push_back(c);
  }
  std::stable_sort(keep.begin(), keep.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  // Early stop: a near-perfect coarse match of one type, clearly ahead of every other type.
  if (!keep.empty() && keep[0].score >= opt.earlyStopScore) {
    double otherType = -1;
    for (const Candidate& c : keep)
      if (c.model != keep[0].model) otherType = std::max(otherType, c.score);
    if (keep[0].score - otherType > 0.1) keep.resize(std::min<size_t>(keep.size(), 2));
  }

  // 8. Coarse-to-fine: every finer level re-renders each surviving candidate at the ground point its
  // match implies (perspective changes the appearance across the image) and re-correlates nearby.
  auto refineAt = [&](Candidate& c, int level, int spp, double radius_px) {
    const auto g = GroundPointAt(camera, groundZ, c.position_px);
    if (!g) {
      c.score = -1;
      return;
    }
    const Reference ref = render(c.model, Pose{*g, c.azimuth_deg}, level, spp);
    const cv::Rect2d around(c.position_px.x - radius_px, c.position_px.y - radius_px, 2 * radius_px, 2 * radius_px);
    const std::vector<Match> m = MatchReference(ref, pyr[static_cast<size_t>(level)], level, around, 1, acc);
    if (m.empty()) {
      c.score = -1;
      return;
    }
    c.score = m[0].score;
    c.position_px = m[0].origin_px;
    const auto g2 = GroundPointAt(camera, groundZ, c.position_px);
    if (g2) c.ground = *g2;
  };
  // The full-resolution confirmation with sample reuse (fig. 6.2.4a): the reference at the candidate's
  // pose is synthesised coarse to fine from level min(L, 2) down to 0, every level reusing the coarser
  // one's node samples and interpolating where four coarse corners agree (reference_synthesis.h).
  auto confirmAt = [&](Candidate& c, double radius_px) {
    const auto g = GroundPointAt(camera, groundZ, c.position_px);
    if (!g) {
      c.score = -1;
      return;
    }
    const auto t0 = Clock::now();
    ReferenceRequest rq;
    rq.stage = &stage;
    rq.model = models[static_cast<size_t>(c.model)].model.get();
    rq.pose = Pose{*g, c.azimuth_deg};
    rq.psfSigma_px = psfSigma;
    rq.margin_px = 3;
    ReferenceSynthesizer syn(rq);
    for (int level = std::min(L, 2); level >= 1; --level) syn.Level(level);
    const Reference ref = syn.Level(0);
    acc.renderNs += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
    acc.references += 1;
    acc.rays += syn.raysTraced();
    acc.raysSaved += syn.raysSaved();
    const cv::Rect2d around(c.position_px.x - radius_px, c.position_px.y - radius_px, 2 * radius_px, 2 * radius_px);
    const std::vector<Match> m = MatchReference(ref, pyr[0], 0, around, 1, acc);
    if (m.empty()) {
      c.score = -1;
      return;
    }
    c.score = m[0].score;
    c.position_px = m[0].origin_px;
    const auto g2 = GroundPointAt(camera, groundZ, c.position_px);
    if (g2) c.ground = *g2;
  };
  auto sortByScore = [](std::vector<Candidate>& v) {
    std::stable_sort(v.begin(), v.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  };
  const bool fixedAzimuth = !cond.search.fullCircle && cond.search.azimuthTo_deg - cond.search.azimuthFrom_deg < 1e-9;
  // Sub-step azimuth (§6.2.2 sweeps in steps): a parabola through the scores at a − δ, a, a + δ
  // (δ = step/2), each re-rendered and re-matched at `level`.
  auto refineAzimuth = [&](Candidate& b, int level, int spp) {
    const double sym = models[static_cast<size_t>(b.model)].model->symmetry_deg;
    if (!opt.refineAzimuth || sym <= 0 || fixedAzimuth) return;
    // Hill-climb in steps of the sweep's increment (the coarse levels may be a step or two off), then a
    // parabola through the three best-bracketing scores, halving the spacing down to step/8.
    const double radius = 2.0 * std::ldexp(1.0, level);
    std::vector<Candidate> cache;  // every evaluated azimuth, re-used when the climb revisits it
    std::mutex cacheMutex;         // the two sides of a bracket are evaluated concurrently
    // The climb compares scores of one kind: the start re-rendered and re-matched at the climb's level too.
    refineAt(b, level, spp, radius);
    cache.push_back(b);
    auto eval = [&](double az) {
      Candidate c;
      {
        const std::lock_guard<std::mutex> lock(cacheMutex);
        for (const Candidate& k : cache)
          if (std::fabs(k.azimuth_deg - az) < 1e-9) return k;
        c = b;
      }
      c.azimuth_deg = az;
      refineAt(c, level, spp, radius);
      const std::lock_guard<std::mutex> lock(cacheMutex);
      cache.push_back(c);
      return c;
    };
    double delta = cond.search.azimuthStep_deg;
    for (int iter = 0, moves = 0; iter < 12 && delta >= cond.search.azimuthStep_deg / 8.0; ++iter) {
      Candidate lo, hi;
      const double a = b.azimuth_deg;
      tbb::parallel_invoke([&] { lo = eval(a - delta); }, [&] { hi = eval(a + delta); });
      if ((lo.score > b.score || hi.score > b.score) && moves < 6) {
        b = lo.score >= hi.score ? lo : hi;  // the maximum lies outside the bracket: move towards it
        ++moves;
        continue;
      }
      double off, val;
      ParabolaVertex(lo.score, b.score, hi.score, delta, off, val);
      if (std::fabs(off) > 1e-9) {
        const Candidate v = eval(a + off);
        if (v.score >= b.score) b = v;
      }
      delta *= 0.5;
    }
    if (!b.levelScores.empty()) b.levelScores.back() = b.score;
  };
  // The azimuth climb runs at level 1 where the part still spans ≥ 2·minObjectPx there (tens of pixels: a
  // fraction of a degree changes the score smoothly); a smaller part is climbed at full resolution, where a
  // level-1 reference of ten-odd pixels scores a pose by its aliasing as much as by its shape.
  const int lastCoarse = L > 0 && 0.5 * maxDiamPx >= 2.0 * opt.minObjectPx ? 1 : 0;
  for (int level = L - 1; level >= lastCoarse; --level) {
    const double radius = 2.5 * std::ldexp(1.0, level + 1);
    tbb::parallel_for(size_t(0), keep.size(), [&](size_t i) { refineAt(keep[i], level, 1, radius); });
    for (Candidate& c : keep) c.levelScores.push_back(c.score);
    sortByScore(keep);
    // Prune: finer levels confirm fewer candidates — half of them, never fewer than two, and never one
    // whose score is within `pruneMargin` of the best.
    const size_t n = std::max<size_t>(2, keep.size() / 2);
    size_t k = keep.size();
    while (k > n && keep[k - 1].score < keep[0].score - opt.pruneMargin) --k;
    keep.resize(k);
  }
  res.timing.refine_ms = Ms(tRefine, Clock::now());
  const auto tAz = Clock::now();
  // Azimuth refinement at the last coarse level (level 1: a quarter of the full-resolution rays, and the
  // part still spans tens of pixels there), for the best survivors of distinct types; then the full-
  // resolution confirmation: the survivors re-rendered at level 0 with the final sensor-area sampling, at
  // their refined azimuths and the positions their matches imply.
  if (!keep.empty()) {
    std::vector<size_t> climb = {0};
    for (size_t i = 1; i < keep.size() && climb.size() < 2; ++i)
      if (keep[i].model != keep[0].model && keep[i].score >= keep[0].score - opt.pruneMargin) climb.push_back(i);
    tbb::parallel_for(size_t(0), climb.size(), [&](size_t i) { refineAzimuth(keep[climb[i]], lastCoarse, 1); });
    if (L > 0) {
      // Only the survivors close to the best reach full resolution (never only one).
      size_t k = std::min<size_t>(keep.size(), 2);
      for (size_t i : climb) k = std::max(k, i + 1);
      keep.resize(k);
      tbb::parallel_for(size_t(0), keep.size(), [&](size_t i) {
        if (opt.reuseSamples)
          confirmAt(keep[i], 3.0);
        else
          refineAt(keep[i], 0, opt.finalSamplesPerSide, 3.0);
      });
      for (Candidate& c : keep) c.levelScores.push_back(c.score);
    } else {
      refineAt(keep[0], 0, opt.finalSamplesPerSide, 2.0);
      keep[0].levelScores.push_back(keep[0].score);
    }
    sortByScore(keep);
  }
  res.timing.azimuth_ms = Ms(tAz, Clock::now());
  // 10. Joint decision over levels: finer levels weigh more (w = 2^−level).
  for (Candidate& c : keep) {
    double sw = 0, s = 0;
    const int n = static_cast<int>(c.levelScores.size());
    for (int i = 0; i < n; ++i) {
      const int level = L - i;
      const double w = std::ldexp(1.0, -std::max(level, 0));
      sw += w;
      s += w * c.levelScores[static_cast<size_t>(i)];
    }
    c.jointScore = sw > 0 ? s / sw : c.score;
    c.azimuth_deg = FoldAzimuth(c.azimuth_deg, models[static_cast<size_t>(c.model)].model->symmetry_deg);
    const auto g = GroundPointAt(camera, groundZ, c.position_px);
    if (g) c.ground = *g;
  }
  std::stable_sort(keep.begin(), keep.end(),
                   [](const Candidate& a, const Candidate& b) { return a.jointScore > b.jointScore; });
  res.candidates = keep;
  if (!keep.empty()) {
    res.best = keep[0];
    res.detected = keep[0].score >= opt.detectThreshold;
  }
  res.timing.render_ms = acc.renderNs * 1e-6;
  res.timing.correlate_ms = acc.correlateNs * 1e-6;
  res.timing.references = acc.references;
  res.timing.rays = acc.rays;
  res.timing.raysSavedByReuse = acc.raysSaved;
  res.timing.total_ms = Ms(tStart, Clock::now());
  return res;
}

}  // namespace etalon
