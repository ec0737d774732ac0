// Scoring recognition results against ground truth: the accuracy figures of docs/recognition.md and of
// `etalon bench` (one answer per photo), and the instance figures of `etalon evaluate` (every object a photo
// holds against every one reported).
#pragma once

#include <string>
#include <vector>

#include "etalon/recognition/recognizer.h"

namespace etalon {

// One object of the bank in a photo, as its truth says it.
struct InstanceTruth {
  std::string type;
  double azimuth_deg = 0;
  double symmetry_deg = 360;
  Vec2 position_px{0.0};
  double diameter_px = 0;  // its size in the image (the truth's span_px); 0: unknown
};

struct Truth {
  bool objectFree = false;
  // The photo's one object (a scene's first): what Score compares the best answer with.
  std::string type;
  double azimuth_deg = 0;
  double symmetry_deg = 360;
  Vec2 position_px{0.0};
  std::vector<InstanceTruth> instances;  // every object of the bank in the photo; none when objectFree
};

struct Outcome {
  Truth truth;
  bool detected = false;
  std::string type;
  double azimuth_deg = 0;
  Vec2 position_px{0.0};
  double score = 0;
  double latency_ms = 0;
  // Derived.
  bool typeCorrect = false;     // object photos: detected and the right type
  double azimuthError_deg = 0;  // modulo the true type's symmetry (object photos with the right type)
  double positionError_px = 0;  // object photos with the right type
  bool falseAlarm = false;      // object-free photo with a detection
  bool miss = false;            // object photo without a detection
};

Outcome Score(const RecognitionResult& r, const Truth& t, double latency_ms);

struct Metrics {
  int photos = 0, objectPhotos = 0, objectFreePhotos = 0;
  double typeAccuracy = 0;                           // over object photos
  double azimuthMedian_deg = 0, azimuthP95_deg = 0;  // over correctly typed photos of oriented types
  double positionMedian_px = 0, positionP95_px = 0;  // over correctly typed photos
  double falseAlarmRate = 0;                         // over object-free photos
  double missRate = 0;                               // over object photos
  double latencyMedian_ms = 0, latencyP95_ms = 0;
};

Metrics Summarize(const std::vector<Outcome>& outcomes);

// Instance matching (docs/cli.md `etalon evaluate`). A report matches a truth instance of its type whose
// position is within MatchRadius_px and whose azimuth is within kInstanceAzimuthTolerance_deg (modulo its
// symmetry). Reports are taken in report order (best first), each matching the nearest such truth instance
// that no earlier report matched.
inline constexpr double kInstanceAzimuthTolerance_deg = 20;
inline constexpr double kInstanceMinRadius_px = 8;
// max(kInstanceMinRadius_px, 0.25 × the instance's image diameter when known).
double MatchRadius_px(const InstanceTruth& t);

struct InstanceMatch {
  int truth = -1;                                     // the matched truth instance, −1: none (a false report)
  double azimuthError_deg = 0, positionError_px = 0;  // when matched
  bool oriented = false;                              // when matched: its type has an azimuth (symmetry ≠ 0)
};

// One photo's reports against its truth instances.
struct InstanceOutcome {
  int truths = 0;
  std::vector<InstanceMatch> reports;  // in report order
  int Matched() const;
};

InstanceOutcome ScoreInstances(const std::vector<Candidate>& reports, const std::vector<InstanceTruth>& truths);

struct InstanceMetrics {
  int photos = 0, reported = 0, truths = 0, matched = 0;
  double precision = 0;                              // matched / reported (0 when nothing is reported)
  double recall = 0;                                 // matched / truths (0 when there is no truth instance)
  double f1 = 0;                                     // 2 P R / (P + R) (0 when both are 0)
  double azimuthMedian_deg = 0, azimuthP95_deg = 0;  // over matched instances of oriented types
  double positionMedian_px = 0, positionP95_px = 0;  // over matched instances
  int emptyPhotos = 0;                               // photos without a truth instance (object-free, distractors only)
  double emptyReportRate = 0;                        // the share of them with any report
};

InstanceMetrics SummarizeInstances(const std::vector<InstanceOutcome>& outcomes);

// The q-quantile (0..1) by linear interpolation; 0 for an empty list.
double Quantile(std::vector<double> v, double q);

}  // namespace etalon
