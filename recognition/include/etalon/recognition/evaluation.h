// Scoring recognition results against ground truth: the accuracy figures of docs/recognition.md and of
// `etalon bench`.
#pragma once

#include <string>
#include <vector>

#include "etalon/recognition/recognizer.h"

namespace etalon {

struct Truth {
  bool objectFree = false;
  std::string type;
  double azimuth_deg = 0;
  double symmetry_deg = 360;
  Vec2 position_px{0.0};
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

// The q-quantile (0..1) by linear interpolation; 0 for an empty list.
double Quantile(std::vector<double> v, double q);

}  // namespace etalon
