#include "demo_common.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "etalon/core/atomic_file.h"
#include "etalon/core/colour.h"
#include "etalon/core/error.h"
#include "etalon/core/gaussian.h"
#include "etalon/core/image_io.h"
#include "etalon/pyramid/reference.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/stage.h"

namespace etalon::demo {

std::filesystem::path PrepareDemoOutputs(const std::string& outDir, bool pictures) {
  PrepareOutputDirectory(outDir);
  const std::filesystem::path out(outDir);
  if (pictures) PrepareOutputDirectory((out / "photos").string());
  return out;
}

std::string AbsoluteOutputDirectory(const std::filesystem::path& out) {
  return std::filesystem::absolute(out).lexically_normal().string();
}

double ExposureForWhite(const SceneDescription& scene, double whiteLevel, double albedo) {
  return AutoExposure(MakeLighting(scene)) * SrgbDecode(whiteLevel / 255.0) / albedo;
}

cv::Mat SimulatePhoto(const SceneDescription& scene, const PhotoChain& chain, Rng& noise) {
  const int W = scene.camera.width, H = scene.camera.height;
  const int pad = GaussianKernelRadius(chain.psfSigma_px);
  // The padded camera keeps the focal length and the principal ray: only the receptor grid grows.
  SceneDescription d = scene;
  const double focal_px = Camera(scene.camera).focal_px();
  d.camera.width = W + 2 * pad;
  d.camera.height = H + 2 * pad;
  d.camera.hfov_deg = Degrees(2.0 * std::atan(0.5 * d.camera.width / focal_px));
  d.settings.shadows = true;
  d.settings.samplesPerPixel = chain.supersample * chain.supersample;
  const RenderOutput r = Render(BuildScene(d));
  const cv::Mat blurred = GaussianBlur(r.radiance, chain.psfSigma_px)(cv::Rect(pad, pad, W, H));
  return ExposeEncodeQuantise(blurred, chain.sensor, noise);
}

cv::Mat RecognizerInput(const cv::Mat& photo8) {
  cv::Mat f;
  photo8.convertTo(f, CV_32FC3);
  return f;
}

cv::Mat DisplayBgr(const cv::Mat& photo8Rgb) {
  cv::Mat bgr;
  cv::cvtColor(photo8Rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

void DrawModelOutline(cv::Mat& bgr, const SceneDescription& conditions, const Model& model, const Vec3& ground,
                      double azimuth_deg, const cv::Scalar& colour) {
  // The object's own pixels (id 2 of a render of it alone in the conditions; its shadow is not outlined),
  // rendered only over its projected box.
  SceneDescription d = conditions;
  d.objects.clear();
  d.settings.samplesPerPixel = 1;
  d.settings.shadows = false;
  Scene scene = BuildScene(d);
  scene.AddObject(model, ground, azimuth_deg);
  scene.Finalize();
  const cv::Rect box = ProjectedFootprint(scene, 0, false, 2) & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (box.width < 1 || box.height < 1) return;
  const RenderOutput r = Render(scene, RenderWindow{box.x, box.y, box.width, box.height, 1});
  cv::Mat full = cv::Mat::zeros(bgr.size(), CV_8U);
  cv::Mat(r.id == 2).copyTo(full(box));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(full, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::drawContours(bgr, contours, -1, colour, 1, cv::LINE_AA);
}

void DrawCaption(cv::Mat& bgr, const std::string& text, int line, double scale, const cv::Scalar& colour) {
  const int step = static_cast<int>(std::lround(36 * scale)) + 2;
  const cv::Point at(6, 6 + step * (line + 1) - step / 4);
  cv::putText(bgr, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(bgr, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

void WriteBgrPng(const std::string& path, const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  WriteImage(path, rgb);
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace etalon::demo
