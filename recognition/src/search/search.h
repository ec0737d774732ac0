// One recognition (§6.2) as a sequence of steps, one method each, in the order Run() takes them:
//
//   MeasurePhoto      photometry (linear luminance) and the photo's PSF and noise (§6.2.4)
//   PlanHypotheses    the search region and its hypothesis cells (hypotheses.cpp)
//   MeasureShapes     each type's thickness and reach at the photo's scale (shape_scale.h)
//   ChooseLevels      the coarsest pyramid level, each type's coarse steps, the photo's pyramid (§6.2.3)
//   CoarsePasses      the coarse sweeps over types × azimuths × cells (coarse_passes.cpp)
//   SelectCandidates  the candidate pool that goes on to finer levels (candidate_pool.cpp)
//   RefineLevels      coarse to fine: re-render at the implied ground point, re-match, prune (refine.cpp)
//   ClimbAndConfirm   the azimuth climb and the full-resolution confirmation (refine.cpp, confirm.cpp)
//   Decide            the joint decision over levels and the detection threshold
//
// With search.max_instances > 1 the steps from CoarsePasses to Decide repeat, once per object: each
// object found joins the stage as known content (SuppressInstance — later references show it hiding and
// shading their candidate, and its own pixels and shadow leave the photo's support), until the best
// remaining candidate is not credible; then every instance is re-matched with all the others rendered
// with it (VerifyInstances, instances.cpp) and kept only if it still explains its part of the photo.
//
// A Search is built for one photo and run once; its stage (camera, lighting, ground) is built once and
// shared by every reference. Private to the recognition module: the public entry is Recognize().
#pragma once

#include <chrono>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "etalon/pyramid/reference.h"
#include "etalon/recognition/recognizer.h"
#include "etalon/renderer/stage.h"
#include "etalon/renderer/top_view.h"
#include "hypotheses.h"
#include "photometric_fit.h"
#include "reference_match.h"
#include "shape_scale.h"

namespace etalon::search {

using Clock = std::chrono::steady_clock;
inline double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

class Search {
 public:
  // photo: as read by ReadImage (CV_32F in the file's units) with its bit depth. The arguments must outlive
  // the search. Throws InputError for a photo that does not fit the conditions.
  Search(const cv::Mat& photo, int bitDepth, const Conditions& conditions, const std::vector<LoadedModel>& models,
         const RecognizeOptions& options);

  RecognitionResult Run();

 private:
  void MeasurePhoto();
  void PlanHypotheses();
  void MeasureShapes();
  void ChooseLevels();
  std::vector<Candidate> CoarsePasses();
  std::vector<Candidate> CoarsePass(const std::vector<HypothesisCell>& cells, int pass, int level);
  // The best placements each coarse reference keeps: 2, and one more per further object that may be found.
  int PeaksPerReference() const;
  // instances.cpp: true when an object found explains candidate `c` — its origin is one's (IsNewInstance
  // false) or lies on one's pixels (not its shadow, where another part may stand) — or it is at the place
  // of a rejected candidate of its type.
  bool Explained(const Candidate& c) const;
  // Model `model`'s azimuth step in coarse pass 1 (localising) or 2 (the sweep at the places found).
  double CoarseStep(int model, int pass) const;
  std::vector<HypothesisCell> PlacesFound(const std::vector<Candidate>& pool) const;
  bool PlacesDiffer(const std::vector<HypothesisCell>& places) const;
  std::vector<Candidate> SelectCandidates(std::vector<Candidate> pool) const;
  void RefineLevels(std::vector<Candidate>& keep);
  void ClimbAndConfirm(std::vector<Candidate>& keep);
  void ClimbAzimuth(Candidate& best, int level, int samplesPerSide);
  // Joint scores, folded azimuths and ground points; sorted best first.
  void Conclude(std::vector<Candidate>& keep) const;
  // The first search's candidates, best, runner-up and margin into the result.
  void Decide(const std::vector<Candidate>& keep);
  // One object: the coarse passes to the confirmation; its candidates best first (empty when none).
  std::vector<Candidate> FindOne();
  // instances.cpp: the found object's pixels and shadow leave the photo's support for the next search, and
  // it joins the stage as known content (later references show it).
  void SuppressInstance(const Candidate& c);
  // instances.cpp: true when `c` is another object than those found (not the same place and type).
  bool IsNewInstance(const Candidate& c) const;
  // instances.cpp: each model's footprint on the ground (its top view), once per search.
  void MeasureFootprints();
  // instances.cpp: true when `c` would share more than kMaxFootprintOverlap of the smaller footprint with
  // an instance found: upright objects standing on the ground cannot interpenetrate.
  bool CollidesWithInstances(const Candidate& c) const;
  // instances.cpp: re-matches every instance with the others rendered into its reference; drops those
  // that no longer explain their part of the photo.
  void VerifyInstances();
  void FillTiming();

  // The reference of model `model` at `pose`, at pyramid `level`, n×n samples per pixel (with its sky-only
  // twin from the same trace when asked).
  Reference RenderAt(int model, const Pose& pose, int level, int samplesPerSide, bool skyTwin = false);
  // Renders a request, counting its time, reference and rays.
  Reference Render(const ReferenceRequest& rq);
  // With fixed content on the stage: what the photo shows of it regardless of the candidate — its
  // objects and the ground in its shadow — rendered once (the stage alone), per pyramid level.
  void RenderFixedContent();
  // The fixed content's masks at every pyramid level from the full-resolution ones.
  void UpdateFixedLevels();
  // The level's photo support for MatchReference: null without fixed content in view.
  const cv::Mat* PhotoSupport(int level) const;
  // What a finer level's match compares (reference_match.h MatchSupport): the photo's support and the
  // template's own support grown by options_.supportMargin_px plus twice the level's blur.
  MatchSupport SupportAt(int level) const;
  // Adds the fixed content's shadow on the ground (outside the candidate) to a level's reference's
  // fixedMask: both are left out of the correlation (reference_match.cpp). Carried fixed content
  // (SearchSpec::carryFixedContent) is part of the template instead: the fixedMask is dropped.
  void MaskFixedShadow(Reference& ref, int level) const;
  // Re-renders the candidate at the ground point its match implies and re-matches it within radius_px —
  // with `fitLight` and the photometric fit on, through MatchAndFit with the reference's sky-only twin.
  void RefineAt(Candidate& c, int level, int samplesPerSide, double radius_px, bool fitLight = false);
  // MatchNear, then, for a reference with a sky-only twin, the match redone with the template fitted to the
  // photo where it matched (photometric_fit.h).
  void MatchAndFit(Candidate& c, const Reference& ref, int level, double radius_px);
  // Matches `ref` (of `level`) within radius_px of the candidate and moves it to the best placement (score −1
  // when there is none).
  void MatchNear(Candidate& c, const Reference& ref, int level, double radius_px);
  // The full-resolution confirmation with sample reuse across levels (fig. 6.2.4a).
  void ConfirmAt(Candidate& c, double radius_px);
  // The level at which the azimuth is climbed: 1 for parts spanning ≥ 2·minObjectPx there, else 0.
  int ClimbLevel() const;
  bool AzimuthFixed() const;
  const Model& ModelOf(int model) const { return *models_[static_cast<size_t>(model)].model; }

  // Inputs.
  const cv::Mat& photo_;
  const int bitDepth_;
  const Conditions& conditions_;
  const std::vector<LoadedModel>& models_;
  const RecognizeOptions& options_;
  const Clock::time_point start_;
  // The photo's stage and what was measured of the photo.
  Stage stage_;
  bool fitLight_ = false;
  double groundZ_ = 0;
  cv::Mat linear_;          // linear luminance
  double psfSigma_px_ = 0;  // the blur the references are adapted to (0 without PSF adaptation)
  // The plan.
  cv::Rect region_;
  std::vector<HypothesisCell> cells_;
  double maxDiameter_px_ = 0;       // the largest candidate's image diagonal at the first hypothesis
  std::vector<ShapeScale> shapes_;  // each model's image measured at the region's centre (shape_scale.h)
  double maxReach_px_ = 0;          // the largest of their reaches
  // The first (localising) pass runs at localiseLevel_, where the largest candidate spans minObjectPx; the
  // candidates start at coarsestLevel_ (≤ localiseLevel_), where every type's typical feature still spans
  // minFeaturePx — the second pass runs there. The two are equal for compact parts.
  int localiseLevel_ = 0;
  int coarsestLevel_ = 0;
  std::vector<cv::Mat> pyramid_;         // the photo's pyramid, levels 0 … localiseLevel_
  cv::Mat fixedFull_, fixedShadowFull_;  // full resolution, CV_8U: fixed content ∪ its ground shadow; the shadow
  cv::Mat baseFixedFull_, baseFixedShadowFull_;  // the same for the stage's own fixed content alone
  std::vector<cv::Mat> fixedShadow_;   // per level, CV_8U: the ground in the fixed content's shadow (empty: none)
  std::vector<cv::Mat> photoSupport_;  // per level, CV_8U: the photo without the fixed content and its shadow
  // Several instances: the stage's own fixed content (the first baseFixed_ of stage_.fixedObjects; the
  // instances found follow it) and the instances found, best first.
  size_t baseFixed_ = 0;
  std::vector<PlacedModel> carried_;  // SearchSpec::carryFixedContent: the fixed content, in the candidate's frame
  struct Found {
    Candidate instance;
    std::optional<Candidate> runnerUp;  // the type decision of the search that found it
    double margin = 0;
  };
  std::vector<Found> instances_;
  std::vector<Candidate> rejected_;   // candidates at or inside an object found (not reported)
  std::vector<Candidate> firstPass_;  // the first coarse pass's candidates, computed once per photo
  cv::Mat suppressedFull_;            // full resolution, CV_8U: the pixels of the objects found
  std::vector<TopView> footprints_;   // per model (MeasureFootprints)
  // Results and counters.
  RecognitionResult result_;
  WorkCounters counters_;
  std::mutex dumpMutex_;
};

}  // namespace etalon::search
