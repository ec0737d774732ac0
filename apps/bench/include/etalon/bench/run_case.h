// One recognition run timed and scored against its truth, and the metrics as JSON: the logic that
// `etalon evaluate` (a set on disk) and `etalon bench` (sets generated in memory) share.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "etalon/core/json_reader.h"
#include "etalon/recognition/evaluation.h"

namespace etalon {

// The truth of a case as `etalon synth` writes it (docs/datasets.md): object_free, type, azimuth_deg,
// symmetry_deg, position_px, and a scene's instances (each with those keys and span_px). Throws InputError
// naming the file and key of a missing or malformed value.
Truth ParseTruth(const JsonReader& r);

struct ScoredRun {
  RecognitionResult result;
  Outcome outcome;
};

// Recognize() on the photo (as ReadImage returns it), its wall time as the latency, scored by Score().
ScoredRun RecognizeAndScore(const cv::Mat& photo, int bitDepth, const Conditions& conditions,
                            const std::vector<LoadedModel>& models, const RecognizeOptions& options,
                            const Truth& truth);

// The fields of `etalon evaluate`'s metrics file, and of its "instances".
nlohmann::json MetricsJson(const Metrics& m);
nlohmann::json InstanceMetricsJson(const InstanceMetrics& m);

}  // namespace etalon
