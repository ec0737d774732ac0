#include "case_render.h"

#include <fmt/format.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "etalon/core/atomic_file.h"
#include "etalon/core/error.h"
#include "etalon/core/image_io.h"
#include "etalon/datasets_synth/povray_export.h"
#include "etalon/renderer/frame_pool.h"
#include "etalon/renderer/render.h"

namespace etalon::synth {
namespace {

constexpr int kRenderStripRows = 64;  // bounds the renderer's per-sample memory for large images

}  // namespace

RenderOutput RenderStrips(const Scene& scene, int threads) {
  const int W = scene.camera.width(), H = scene.camera.height();
  RenderOutput all;
  all.radiance.create(H, W, CV_32FC3);
  all.id.create(H, W, CV_16U);
  FramePool pool;  // the strips are frames of one size
  RenderOptions ro;
  ro.threads = threads;
  ro.framePool = &pool;
  for (int y0 = 0; y0 < H; y0 += kRenderStripRows) {
    const int h = std::min(kRenderStripRows, H - y0);
    const RenderOutput r = Render(scene, RenderWindow{0, y0, W, h, 1}, ro);
    r.radiance.copyTo(all.radiance(cv::Rect(0, y0, W, h)));
    r.id.copyTo(all.id(cv::Rect(0, y0, W, h)));
  }
  return all;
}

cv::Mat RenderWithPovray(const Scene& scene, int supersample, const std::string& id) {
  char tmpl[] = "/tmp/etalon-synth-pov-XXXXXX";
  if (!::mkdtemp(tmpl))
    throw InputError("", "povray", fmt::format("cannot create a temporary directory for case {}", id));
  const std::filesystem::path dir(tmpl);
  struct Cleanup {
    std::filesystem::path d;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
    }
  } cleanup{dir};
  pov::PovExportOptions ex;
  ex.mode = pov::PovMode::kRadiosity;
  ex.nativeShapes = true;
  const std::string pov = (dir / "scene.pov").string(), hdr = (dir / "photo.hdr").string();
  WriteFileAtomically(pov, pov::ExportPovScene(scene, ex));
  pov::PovRunOptions run;
  run.width = scene.camera.width();
  run.height = scene.camera.height();
  run.threads = 1;  // cases run in parallel
  run.output = pov::PovOutput::kHdr;
  run.supersample = supersample;
  run.workDir = dir.string();
  const pov::PovRunResult r = pov::RunPovray(pov, hdr, run);
  std::error_code ec;
  if (r.exitCode != 0 || !std::filesystem::exists(hdr, ec)) {
    std::ifstream log(r.logFile);
    std::string line, last;
    while (std::getline(log, line))
      if (!line.empty()) last = line;
    throw InputError("", "povray", fmt::format("POV-Ray failed on case {} (exit {}): {}", id, r.exitCode, last));
  }
  cv::Mat rad = ReadImage(hdr);
  if (rad.channels() != 3 || rad.cols != run.width || rad.rows != run.height)
    throw InputError(hdr, "", fmt::format("POV-Ray wrote an unexpected image for case {}", id));
  // The export scaled radiance by the display exposure (a white surface facing the sun and sky = 1).
  rad *= 1.0 / AutoExposure(scene.lighting);
  return rad;
}

}  // namespace etalon::synth
