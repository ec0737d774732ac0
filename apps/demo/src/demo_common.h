// What the two demos share: the simulated camera (render + PSF + exposure + sRGB + noise, datasets_synth's
// photo chain), the output directory, atomic text output, overlays and medians.
#pragma once

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "etalon/datasets_synth/photo_chain.h"
#include "etalon/recognition/conditions.h"
#include "etalon/recognition/recognizer.h"
#include "etalon/renderer/scene_io.h"

namespace etalon::demo {

// The camera chain of a simulated photo.
struct PhotoChain {
  int supersample = 3;     // n×n sensor-area samples per pixel
  double psfSigma_px = 1;  // Gaussian PSF of the optics
  SensorParams sensor;     // exposure and read noise (8-bit units)
};

// Prepares the output directory `outDir` (and its photos/ when `pictures`) and returns it as a path.
std::filesystem::path PrepareDemoOutputs(const std::string& outDir, bool pictures);

// The output directory as the closing log lines name it: absolute and normalised.
std::string AbsoluteOutputDirectory(const std::filesystem::path& out);

// The camera's fixed exposure under the lighting of `scene`: a surface of albedo `albedo` facing the key
// light reads `whiteLevel` of 255.
double ExposureForWhite(const SceneDescription& scene, double whiteLevel, double albedo);

// Renders `scene` (with its objects) through the chain: the image is rendered with a border of the PSF
// kernel's radius so the blur sees real scene at the edges, blurred in linear radiance, then exposed,
// sRGB-encoded, noised and quantised (datasets_synth/photo_chain.h). Returns CV_8UC3 (R, G, B).
cv::Mat SimulatePhoto(const SceneDescription& scene, const PhotoChain& chain, Rng& noise);

// An 8-bit photo as `Recognize` takes it (what ReadImage returns for a PNG): CV_32FC3 in 0..255.
cv::Mat RecognizerInput(const cv::Mat& photo8);

// The photo as an OpenCV BGR display image.
cv::Mat DisplayBgr(const cv::Mat& photo8Rgb);

// Draws the outline of `model` placed at `pose`, rendered under `conditions` (no shadow), onto `bgr`.
void DrawModelOutline(cv::Mat& bgr, const SceneDescription& conditions, const Model& model, const Vec3& ground,
                      double azimuth_deg, const cv::Scalar& colour);

// A caption line with a dark halo, readable on any background; `line` counts from the top.
void DrawCaption(cv::Mat& bgr, const std::string& text, int line, double scale = 0.5,
                 const cv::Scalar& colour = cv::Scalar(255, 255, 255));

// Writes a BGR image as PNG (atomically, through renderer's WriteImage).
void WriteBgrPng(const std::string& path, const cv::Mat& bgr);

double Median(std::vector<double> v);

using Clock = std::chrono::steady_clock;
inline double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace etalon::demo
