// Recognition by adaptive references (§6.2): for every candidate type and azimuth, synthesise the
// reference under the photo's conditions, blur it to the photo's PSF, correlate it with the photo's
// pyramid coarse-to-fine, and take the global maximum over types × azimuths × positions.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "etalon/recognition/conditions.h"
#include "etalon/renderer/scene.h"

namespace etalon {

struct RecognizeOptions {
  bool pyramid = true;     // false: a flat full-resolution search (the baseline of §6.2.3)
  int coarsestLevel = -1;  // −1: chosen so the object spans ≥ minObjectPx at the coarsest level
  int minObjectPx = 16;
  int maxLevel = 3;
  int topK = 6;                   // candidates kept after the coarse sweep besides each type's best (never only one)
  int perType = 2;                // each type's best distinct azimuths kept after the coarse sweep
  double pruneMargin = 0.05;      // finer levels keep every candidate this close to the best
  double typePruneMargin = 0.15;  // … and every type's best candidate this close (0: none kept for its type)
  double earlyStopScore = 0.97;   // a coarse maximum this high, clearly ahead of other types, keeps 2 candidates
  double detectThreshold = 0.55;  // below: detected = false (calibrated on object-free photos, docs/recognition.md)
  bool psfAdaptation = true;      // false: references are not blurred (the §6.2.4 baseline)
  int finalSamplesPerSide =
      1;  // sensor-area samples of the full-resolution references (n×n; 2 costs 4× the rays for no measured gain)
  bool refineAzimuth = true;
  bool reuseSamples = true;  // full-resolution confirmation synthesised coarse to fine with sample reuse (fig. 6.2.4a;
                             // its node cubature replaces finalSamplesPerSide); false: a plain level-0 render
  double reSweepAngle_deg =
      4;  // the sweep is repeated at the found place when it is seen this much off the first hypothesis
  // The coarse passes sweep coarser than the azimuth step: at the coarsest level the part spans only
  // minObjectPx…2·minObjectPx pixels, where a few degrees move its outline by less than a pixel. The first
  // (localising) pass sweeps every hypothesis cell in localiseStep_deg, the second (at the places found) in
  // sweepStep_deg — each at least the azimuth step and at most half the swept range; the azimuth climb at
  // level 1 then walks the azimuth step's own grid. 0: the azimuth step itself.
  double localiseStep_deg = 90;
  double sweepStep_deg = 15;
  // The search follows the part's shape (docs/recognition.md "Shape-adaptive coarse passes"): each type's
  // thickness and reach are measured on a rendering of it at the photo's scale; the candidates start at the
  // coarsest level where every type's typical feature spans ≥ minFeaturePx (and the largest part
  // minObjectPx), and the first (localising) pass runs where it spans ≥ minLocaliseFeaturePx (≤ minFeaturePx
  // makes it the same level). Each type's coarse steps (at most the two above) turn its farthest feature by
  // at most localiseTurn (first pass; 0: no limit) and sweepTurn (second pass) times its thickness per half
  // step. shapeAdaptive = false: the level by size only, every type in localiseStep_deg and sweepStep_deg.
  // The azimuth climb and the full-resolution confirmation fit the photo's own sun/sky balance and the
  // part's and belt's gains (photometric_fit.h, docs/recognition.md "Photometric fit"); false: the
  // references' shading as rendered.
  bool photometricFit = true;
  bool photometricFitClimb = true;  // … also in the azimuth climb (false: the confirmation only)
  bool shapeAdaptive = true;
  double minFeaturePx = 2.5;
  double minLocaliseFeaturePx = 2.5;
  double localiseTurn = 0;
  double sweepTurn = 0.2;
  double secondPlaceMargin =
      0.1;  // a second place gets the full sweep when its first-pass score is this close to the best
  // Finer levels (refinement, climb, confirmation) correlate on the reference's own support — object ∪
  // shadow grown by this many level pixels plus twice the level's PSF sigma — so that belt texture, clutter
  // and neighbours around the part do not weigh in; −1: the whole template window (the coarse passes
  // always use the whole window, where the part is only tens of pixels and its surround is belt).
  int supportMargin_px = -1;
  double maxScaleChange = 0.25;  // hypothesis cells are split until the object's scale varies less than this
  std::string dumpDir;           // when set, correlation maps of the coarse sweep are written there (EXR)
};

struct Candidate {
  int model = -1;
  std::string type;
  double azimuth_deg = 0;
  Vec2 position_px{0.0};            // image projection of the model origin
  Vec3 ground{0.0};                 // the origin on the ground plane
  double score = 0;                 // correlation at the finest level reached
  double jointScore = 0;            // all levels' scores combined (finer levels weigh more)
  std::vector<double> levelScores;  // coarsest first
};

// How the search swept one candidate type (shape_scale.h): what it measured of the type's image and the
// coarse steps it chose from that.
struct TypePlan {
  std::string type;
  double diameter_px = 0, thickness_px = 0, reach_px = 0;  // full-resolution px, at the region's centre
  double localiseStep_deg = 0, sweepStep_deg = 0;          // the first and second coarse passes' steps
};

struct RecognitionTiming {
  double total_ms = 0, psf_ms = 0, render_ms = 0, correlate_ms = 0;  // render/correlate: summed over threads
  double sweep_ms = 0, refine_ms = 0, azimuth_ms = 0;                // wall time of the phases (summed over
                                                                     // the instances' searches)
  double verify_ms = 0;  // wall time of the joint verification of several instances
  std::int64_t references = 0;
  std::int64_t rays = 0;              // primary + shadow rays traced for references
  std::int64_t raysSavedByReuse = 0;  // rays a finer level did not trace thanks to the coarser level's samples
};

struct RecognitionResult {
  bool detected = false;
  Candidate best;
  // Every credible object found, best first, one per physical object, at most search.max_instances
  // (conditions.h); empty when nothing is credible. instances[0] is `best` when detected.
  std::vector<Candidate> instances;
  std::vector<Candidate> candidates;  // best first
  // The best candidate of another type than `best`, and the margin of the type decision: best.jointScore −
  // runnerUp.jointScore (≥ 0; absent with one candidate type). Both are confirmed at full resolution.
  std::optional<Candidate> runnerUp;
  double margin = 0;
  double psfSigma_px = 0;
  bool psfEstimated = false;
  double noiseSigma = 0;
  int coarsestLevel = 0;
  int hypothesisCells = 1;
  bool secondPass = false;      // the sweep was repeated at the place the first pass found
  std::vector<TypePlan> plans;  // one per candidate model, in the models' order
  RecognitionTiming timing;
};

struct LoadedModel {
  std::string file;
  std::shared_ptr<const Model> model;
};

// photo: as read by ReadImage (CV_32F in the file's units) with its bit depth.
RecognitionResult Recognize(const cv::Mat& photo, int bitDepth, const Conditions& conditions,
                            const std::vector<LoadedModel>& models, const RecognizeOptions& options = {});

// The ground point seen at full-resolution image position px (nullopt when the ray misses the ground).
std::optional<Vec3> GroundPointAt(const Camera& camera, double groundHeight, const Vec2& px);

// Azimuth folded into one symmetry period and [0, 360): period 0 (a body of revolution) gives 0.
double FoldAzimuth(double azimuth_deg, double symmetry_deg);

// Smallest difference between two azimuths modulo the symmetry period.
double AzimuthError(double a_deg, double b_deg, double symmetry_deg);

}  // namespace etalon
