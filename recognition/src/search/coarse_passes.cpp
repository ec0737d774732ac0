// The coarse sweeps (§6.2.2): every type × azimuth × hypothesis cell at the coarsest level, the model
// rotated (shading and shadows change with rotation, so the image is never rotated).
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "azimuth_sweep.h"
#include "etalon/core/image_io.h"
#include "search.h"

namespace etalon::search {

std::vector<Candidate> Search::CoarsePass(const std::vector<HypothesisCell>& cells, int pass, int level) {
  struct Task {
    int model;
    double azimuth;
    int cell;
  };
  std::vector<Task> tasks;
  for (size_t m = 0; m < models_.size(); ++m) {
    const double symmetry = models_[m].model->symmetry_deg;
    const double step = CoarseStep(static_cast<int>(m), pass);
    for (double a : SweepAzimuths(CoarseSpec(conditions_.search, symmetry, step), symmetry))
      for (size_t c = 0; c < cells.size(); ++c) tasks.push_back({static_cast<int>(m), a, static_cast<int>(c)});
  }
  const bool dump = !options_.dumpDir.empty();
  std::vector<std::vector<Match>> taskMatches(tasks.size());
  tbb::parallel_for(size_t(0), tasks.size(), [&](size_t i) {
    const Task& t = tasks[i];
    const HypothesisCell& cell = cells[static_cast<size_t>(t.cell)];
    const Reference ref = RenderAt(t.model, Pose{cell.ground, t.azimuth}, level, 1);
    cv::Mat corr;
    taskMatches[i] = MatchReference(ref, pyramid_[static_cast<size_t>(level)], level, cell.rect, PeaksPerReference(),
                                    counters_, dump ? &corr : nullptr, MatchSupport{PhotoSupport(level), -1});
    if (dump && !corr.empty()) {
      std::lock_guard<std::mutex> lock(dumpMutex_);
      WriteImage(fmt::format("{}/corr_pass{}_L{}_{}_az{:05.1f}_cell{}.exr", options_.dumpDir, pass, level,
                             ModelOf(t.model).name, t.azimuth, t.cell),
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
      c.type = ModelOf(c.model).name;
      c.azimuth_deg = tasks[i].azimuth;
      c.position_px = m.origin_px;
      c.score = m.score;
      out.push_back(c);
    }
  std::stable_sort(out.begin(), out.end(), [](const Candidate& x, const Candidate& y) { return x.score > y.score; });
  return out;
}

std::vector<HypothesisCell> Search::PlacesFound(const std::vector<Candidate>& pool) const {
  std::vector<HypothesisCell> places;
  const double objectPx = std::max(8.0, 0.5 * maxDiameter_px_);
  for (const Candidate& c : pool) {
    if (places.size() >= 2) break;
    // A second place is only worth a full sweep when it competes with the best one.
    if (!places.empty() && c.score < pool[0].score - options_.secondPlaceMargin) break;
    bool near = false;
    for (const HypothesisCell& p : places)
      near = near || glm::length(Vec2(p.rect.x + 0.5 * p.rect.width, p.rect.y + 0.5 * p.rect.height) - c.position_px) <
                         objectPx;
    if (near) continue;
    const auto g = GroundPointAt(stage_.camera, groundZ_, c.position_px);
    if (!g) continue;
    // The second pass searches every origin the found match leaves possible: another type matched on a part
    // of the object may have put its origin anywhere within the object's reach of the true one.
    const double r = std::max(0.5 * objectPx, maxReach_px_) + 3.0 * std::ldexp(1.0, localiseLevel_);
    places.push_back({cv::Rect2d(c.position_px.x - r, c.position_px.y - r, 2 * r, 2 * r) & cv::Rect2d(region_), *g});
  }
  return places;
}

bool Search::PlacesDiffer(const std::vector<HypothesisCell>& places) const {
  const Vec3& eye = stage_.camera.position();
  bool differs = false;
  for (const HypothesisCell& p : places) {
    const Vec3 dNew = glm::normalize(p.ground - eye);
    double best = 180;
    for (const HypothesisCell& c1 : cells_)
      best = std::min(best, Degrees(std::acos(std::clamp(glm::dot(dNew, glm::normalize(c1.ground - eye)), -1.0, 1.0))));
    differs = differs || best > options_.reSweepAngle_deg;
  }
  return differs;
}

std::vector<Candidate> Search::CoarsePasses() {
  // The first pass only localises: it sweeps in each type's localising step (a coarse level cannot resolve
  // a 5° step of a part a few tens of pixels wide anyway); the second pass sweeps in each type's sweep step
  // at the places found.
  const bool localiseCoarsely = options_.pyramid && options_.localiseStep_deg > conditions_.search.azimuthStep_deg;
  // The first pass sweeps the whole region once per photo: a later object's search takes its candidates
  // from it (every reference kept a peak per object it may find), less those an object found explains.
  if (firstPass_.empty()) firstPass_ = CoarsePass(cells_, 1, localiseLevel_);
  std::vector<Candidate> pool;
  for (const Candidate& c : firstPass_)
    if (!Explained(c)) pool.push_back(c);
  // Second pass (re-render at the found ground position): the appearance of a part depends on where it
  // stands — perspective changes its scale and the side it shows. The sweep is repeated with hypotheses at
  // the best distinct places found, if they are seen from a direction noticeably different from the first
  // pass's hypothesis, or the first pass swept coarser than the azimuth step, or thin features need a finer
  // level than the first pass's.
  const std::vector<HypothesisCell> places = PlacesFound(pool);
  const bool finerLevel = coarsestLevel_ < localiseLevel_;
  if ((localiseCoarsely || finerLevel || PlacesDiffer(places)) && !places.empty()) {
    std::vector<Candidate> second = CoarsePass(places, 2, coarsestLevel_);
    // Scores of different levels do not compare: at a finer level the first pass has only localised.
    if (finerLevel) pool.clear();
    pool.insert(pool.end(), second.begin(), second.end());
    result_.secondPass = true;
  } else if (finerLevel) {
    coarsestLevel_ = localiseLevel_;  // no place to sweep: the candidates are the first pass's
    result_.coarsestLevel = coarsestLevel_;
  }
  return pool;
}

}  // namespace etalon::search
