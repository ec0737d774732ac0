#include "case_render.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "etalon/core/atomic_file.h"
#include "etalon/core/error.h"
#include "etalon/core/image_io.h"
#include "etalon/datasets_synth/povray_export.h"
#include "etalon/renderer/frame_pool.h"
#include "etalon/renderer/render.h"
#include "external_process.h"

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
  const TemporaryDirectory dir("etalon-synth-pov", "povray", "case " + id);
  pov::PovExportOptions ex;
  ex.mode = pov::PovMode::kRadiosity;
  ex.nativeShapes = true;
  const std::string pov = dir.File("scene.pov"), hdr = dir.File("photo.hdr");
  WriteFileAtomically(pov, pov::ExportPovScene(scene, ex));
  pov::PovRunOptions run;
  run.width = scene.camera.width();
  run.height = scene.camera.height();
  run.threads = 1;  // cases run in parallel
  run.output = pov::PovOutput::kHdr;
  run.supersample = supersample;
  run.workDir = dir.path().string();
  const pov::PovRunResult r = pov::RunPovray(pov, hdr, run);
  std::error_code ec;
  if (r.exitCode != 0 || !std::filesystem::exists(hdr, ec))
    throw InputError(
        "", "povray",
        fmt::format("POV-Ray failed on case {} (exit {}): {}", id, r.exitCode, LastLine(ReadLog(r.logFile))));
  cv::Mat rad = ReadImage(hdr);
  if (rad.channels() != 3 || rad.cols != run.width || rad.rows != run.height)
    throw InputError(hdr, "", fmt::format("POV-Ray wrote an unexpected image for case {}", id));
  // The export scaled radiance by the display exposure (a white surface facing the sun and sky = 1).
  rad *= 1.0 / AutoExposure(scene.lighting);
  return rad;
}

cycles::CyclesExportOptions CyclesCaseOptions(int samples, double tau0, std::uint64_t seed, const std::string& id) {
  cycles::CyclesExportOptions o;
  o.mode = cycles::CyclesMode::kPhoto;
  o.samples = samples;
  o.threads = 1;  // cases run in parallel
  o.tau0 = tau0;
  // Cycles' seed from the set's seed and the case id (FNV-1a): every case samples differently, reproducibly.
  std::uint64_t h = 1469598103934665603ull ^ seed;
  for (char ch : id) h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
  o.seed = static_cast<int>(h % 2147483647ull);
  return o;
}

CyclesRender RenderWithCycles(const Scene& scene, const cycles::CyclesExportOptions& options, const std::string& id) {
  const TemporaryDirectory dir("etalon-synth-cycles", "cycles", "case " + id);
  cycles::CyclesExportOptions o = options;
  o.workDir = dir.path().string();
  o.photoFile = dir.File("photo.exr");
  o.indexFile = dir.File("index.exr");
  const std::string script = dir.File("scene.py");
  WriteFileAtomically(script, cycles::ExportCyclesScript(scene, o));
  const cycles::CyclesRunResult r = cycles::RunBlender(script, o.workDir);
  std::error_code ec;
  if (r.exitCode != 0 || !std::filesystem::exists(o.photoFile, ec) || !std::filesystem::exists(o.indexFile, ec))
    throw InputError("", "cycles",
                     fmt::format("Blender failed on case {} (exit {}): {}", id, r.exitCode, r.lastMessage));
  CyclesRender out;
  out.radiance = cycles::ReadCyclesRadiance(o.photoFile);
  out.id = cycles::ReadCyclesIds(o.indexFile);
  if (out.radiance.cols != scene.camera.width() || out.radiance.rows != scene.camera.height() ||
      out.id.size() != out.radiance.size())
    throw InputError(o.photoFile, "", fmt::format("Blender wrote an image of an unexpected size for case {}", id));
  return out;
}

}  // namespace etalon::synth
