// `etalon render SCENE.json -o OUT …`: renders a scene file (docs/cli.md).
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <utility>
#include <vector>

#include "commands.h"
#include "etalon/core/atomic_file.h"
#include "etalon/core/image_io.h"
#include "etalon/core/json_reader.h"
#include "etalon/core/limits.h"
#include "etalon/renderer/frame_pool.h"
#include "etalon/renderer/model_io.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"
#include "flag_values.h"
#include "search_options.h"

namespace etalon::app {
namespace {

// The quality of a .jpg/.jpeg render (8-bit sRGB, as a camera would save it).
constexpr int kRenderJpegQuality = 95;

struct RenderArgs {
  std::string scene, out, id, shadow, depth, normal;
  std::vector<std::string> addObjects;  // MODEL.json@x,y[,azimuth_deg]
  int width = 0, height = 0, threads = 0, bits = 0, step = 1;
  std::vector<int> roi;
  bool quiet = false;
};

// One --add-object value, MODEL.json@x,y[,azimuth_deg]: the model file (relative to the working directory)
// placed on the ground plane at (x, y) — z the ground's height, 0 without a ground — turned by the azimuth.
PlacedModel ParseAddObject(const std::string& spec, const SceneDescription& d) {
  const size_t at = spec.rfind('@');
  auto bad = [&](const std::string& why) {
    return InputError("", "--add-object", fmt::format("\"{}\": {} (expected MODEL.json@x,y[,azimuth_deg])", spec, why));
  };
  if (at == std::string::npos || at == 0) throw bad("no model file before '@'");
  std::vector<double> v;
  std::string rest = spec.substr(at + 1);
  size_t pos = 0;
  while (pos <= rest.size()) {
    const size_t comma = rest.find(',', pos);
    v.push_back(
        ParseNumber(rest.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos), "--add-object"));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  if (v.size() != 2 && v.size() != 3) throw bad(fmt::format("{} numbers after '@'", v.size()));
  const double z = d.ground ? d.ground->height : 0.0;
  return PlacedModel{std::make_shared<Model>(LoadModel(spec.substr(0, at))), Vec3(v[0], v[1], z),
                     v.size() == 3 ? v[2] : 0.0};
}

// Fails unless `path` has one of `exts` and a file can be created in its directory (probed with a scratch
// file, removed at once), so a bad output path is reported before the render, and nothing is written.
void CheckOutputPath(const std::string& path, const std::string& flag, std::initializer_list<const char*> exts) {
  if (path.empty()) throw InputError("", flag, "needs a file name");
  const std::string ext = ExtensionOf(path);
  bool ok = false;
  std::string list;
  size_t i = 0;
  for (const char* e : exts) {
    ok = ok || ext == e;
    list += (i == 0 ? "" : i + 1 == exts.size() ? " or " : ", ") + std::string(e);
    ++i;
  }
  if (!ok)
    throw InputError(
        path, "",
        fmt::format("{} must be a {} file, got {}", flag, list, ext.empty() ? "no extension" : "\"" + ext + "\""));
  CheckWritable(path);
  std::error_code ec;
  std::filesystem::remove(CreateTemporaryBeside(path), ec);  // a file can be created there
}

// The output images of one run, all or none: each is written to a hidden staging file beside its target,
// and only when every one has been written are they renamed into place. On any failure (or an exception
// from elsewhere) the staging files are removed, so no partial set of outputs is ever left behind.
class StagedOutputs {
 public:
  StagedOutputs() = default;
  StagedOutputs(const StagedOutputs&) = delete;
  StagedOutputs& operator=(const StagedOutputs&) = delete;
  ~StagedOutputs() {
    std::error_code ec;
    for (const Item& it : items_)
      if (!it.committed) std::filesystem::remove(it.stage, ec);
  }

  void Write(const std::string& path, const cv::Mat& image, int jpegQuality = ImageWriteOptions{}.jpegQuality) {
    CheckWritable(path);
    // The staging file is the atomic writer's temporary beside the target (written atomically itself).
    const std::string stage = CreateTemporaryBeside(path);
    items_.push_back({stage, path, false});  // removed by the destructor unless committed
    try {
      WriteImage(stage, image, ImageWriteOptions{jpegQuality});
    } catch (const InputError& e) {
      std::string problem = e.problem();
      for (size_t pos = 0; (pos = problem.find(stage, pos)) != std::string::npos; pos += path.size())
        problem.replace(pos, stage.size(), path);
      throw InputError(path, e.jsonPath(), problem);
    }
  }

  void Commit() {
    for (Item& it : items_) {
      std::error_code ec;
      std::filesystem::rename(it.stage, it.target, ec);
      if (ec) {
        // Take back the outputs already in place: the run failed as a whole.
        for (Item& done : items_)
          if (done.committed) std::filesystem::remove(done.target, ec);
        throw InputError(it.target, "", fmt::format("cannot write: {}", ec.message()));
      }
      it.committed = true;
    }
  }

 private:
  struct Item {
    std::string stage, target;
    bool committed;
  };
  std::vector<Item> items_;
};

void CheckDistinctOutputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::error_code ec;
  for (size_t i = 0; i < outputs.size(); ++i)
    for (size_t k = 0; k < i; ++k) {
      const auto a = std::filesystem::weakly_canonical(std::filesystem::absolute(outputs[i].second, ec), ec);
      const auto b = std::filesystem::weakly_canonical(std::filesystem::absolute(outputs[k].second, ec), ec);
      if (a == b)
        throw InputError(outputs[i].second, "",
                         fmt::format("{} names the same file as {}", outputs[i].first, outputs[k].first));
    }
}

// --width/--height: the camera resampled to the new size, keeping its field of view (the image is resampled,
// not cropped).
void ResizeCamera(const RenderArgs& a, CameraSpec& camera) {
  // Keep the field of view: the image is resampled, not cropped.
  const Camera original(camera);
  const double hfov = Degrees(2.0 * std::atan(0.5 * original.width() / original.focal_px()));
  const double vfovTan = 0.5 * original.height() / original.focal_px();
  // The side not given follows the camera's aspect ratio; it must stay a valid size (a camera 1 px wide
  // and 100 px high at --height 10 would be 0 px wide).
  const double w = a.width > 0 ? a.width : std::round(original.width() * double(a.height) / original.height());
  const double h = a.height > 0 ? a.height : std::round(original.height() * double(a.width) / original.width());
  const char* flag = a.width > 0 ? "--width" : "--height";
  if (!(w >= 1 && h >= 1 && w <= kMaxCameraSide && h <= kMaxCameraSide))
    throw InputError("", flag,
                     fmt::format("keeping the camera's {}x{} aspect ratio gives a {}x{} image (each side must be 1 to "
                                 "{}); give both --width and --height",
                                 original.width(), original.height(), w, h, kMaxCameraSide));
  if (w * h > static_cast<double>(kMaxImagePixels))
    throw InputError("", flag,
                     fmt::format("a {}x{} image has {} pixels, more than the limit of {} (16384x16384)", w, h,
                                 static_cast<std::int64_t>(w * h), kMaxImagePixels));
  camera.width = static_cast<int>(w);
  camera.height = static_cast<int>(h);
  camera.hfov_deg =
      a.width > 0 || a.height == 0 ? hfov : Degrees(2.0 * std::atan(vfovTan * camera.width / camera.height));
  // The lens keeps its coefficients (normalised coordinates scale with the image), but a new aspect ratio
  // reaches other parts of the lens, where it may fold.
  const std::string problem = CameraDistortionProblem(camera);
  if (!problem.empty())
    throw InputError("", flag,
                     fmt::format("at {}x{} the camera's distortion {}", camera.width, camera.height, problem));
}

// The rendered window: the whole image, or --roi x,y,w,h inside it.
RenderWindow WindowOf(const RenderArgs& a, const Camera& camera) {
  RenderWindow w = RenderWindow::Full(camera);
  if (!a.roi.empty()) {
    if (a.roi.size() != 4) throw InputError("", "--roi", "must be x,y,w,h");
    w = RenderWindow{a.roi[0], a.roi[1], a.roi[2], a.roi[3], 1};
    const std::string given = fmt::format("{},{},{},{}", w.x0, w.y0, w.width, w.height);
    if (w.width <= 0 || w.height <= 0)
      throw InputError("", "--roi", fmt::format("the width and height must be > 0, got {}", given));
    if (w.x0 < 0 || w.y0 < 0 || w.width > camera.width() - w.x0 || w.height > camera.height() - w.y0)
      throw InputError("", "--roi",
                       fmt::format("{} does not lie inside the {}x{} image", given, camera.width(), camera.height()));
  }
  return w;
}

int RunRender(const RenderArgs& a) {
  if (a.scene.empty()) throw InputError("", "scene", "needs a file name");
  // Check every output before the (possibly long) render, so bad paths fail fast and write nothing.
  CheckOutputPath(a.out, "-o", {".exr", ".png", ".tif", ".tiff", ".jpg", ".jpeg"});
  const std::string ext = ExtensionOf(a.out);
  if ((ext == ".jpg" || ext == ".jpeg") && a.bits == 16)
    throw InputError("", "--bit-depth", "a JPEG output has 8 bits per channel, not 16");
  std::vector<std::pair<std::string, std::string>> outputs{{"-o", a.out}};
  const std::pair<const char*, const std::string*> extra[] = {
      {"--id", &a.id}, {"--shadow", &a.shadow}, {"--depth", &a.depth}, {"--normal", &a.normal}};
  for (const auto& [flag, path] : extra) {
    if (path->empty()) continue;
    CheckOutputPath(*path, flag,
                    std::string(flag) == "--id" || std::string(flag) == "--shadow"
                        ? std::initializer_list<const char*>{".png"}
                        : std::initializer_list<const char*>{".exr"});
    outputs.emplace_back(flag, *path);
  }
  CheckDistinctOutputs(outputs);

  const ThreadLimit threadLimit(a.threads);
  const auto t0 = std::chrono::steady_clock::now();
  // One file language: a conditions file renders as the scene it describes (its search, psf, camera_response
  // and uncertainty keys are the recogniser's and are ignored here), with --add-object's models placed in it.
  const JsonDocument doc = JsonDocument::Load(a.scene);
  SceneDescription d = ParseSceneDescription(doc.Root(), {"search", "psf", "camera_response", "uncertainty"});
  for (const std::string& spec : a.addObjects) d.objects.push_back(ParseAddObject(spec, d));
  if (a.width > 0 || a.height > 0) ResizeCamera(a, d.camera);
  const Scene scene = BuildScene(d);
  RenderWindow w = WindowOf(a, scene.camera);
  w.step = a.step;
  const auto t1 = std::chrono::steady_clock::now();
  // A pool for one frame: its buffers are whole 2 MiB huge pages from the start (frame_pool.h).
  FramePool pool;
  RenderOptions opt;
  opt.threads = a.threads;
  opt.framePool = &pool;
  const RenderOutput r = Render(scene, w, opt);
  const auto t2 = std::chrono::steady_clock::now();

  StagedOutputs staged;
  if (ext == ".exr") {
    staged.Write(a.out, r.radiance);
  } else {
    // With camera optics the output is image irradiance (or exposure): the automatic scale follows (1.7.4).
    const double exposure = scene.settings.exposure > 0 ? scene.settings.exposure
                            : scene.optics              ? AutoExposure(scene.lighting) / OpticsGain(*scene.optics)
                                                        : AutoExposure(scene.lighting);
    const int bits = a.bits > 0 ? a.bits : 8;
    staged.Write(a.out,
                 scene.settings.response ? EncodeWithResponse(r.radiance, exposure, bits, *scene.settings.response)
                                         : EncodeDisplay(r.radiance, exposure, bits),
                 kRenderJpegQuality);
  }
  if (!a.id.empty()) staged.Write(a.id, r.id);
  if (!a.shadow.empty()) staged.Write(a.shadow, r.shadow);
  if (!a.depth.empty()) staged.Write(a.depth, r.depth);
  if (!a.normal.empty()) staged.Write(a.normal, r.normal);
  staged.Commit();
  const auto t3 = std::chrono::steady_clock::now();
  if (!a.quiet) {
    auto ms = [](auto x, auto y) { return std::chrono::duration<double, std::milli>(y - x).count(); };
    std::cout << fmt::format(
        "wrote {} ({}x{}): load {:.1f} ms, render {:.1f} ms, write {:.1f} ms; {} primary + {} shadow rays "
        "({} shadow rays skipped by shadow shells)\n",
        a.out, r.radiance.cols, r.radiance.rows, ms(t0, t1), ms(t1, t2), ms(t2, t3), r.stats.primaryRays,
        r.stats.shadowRays, r.stats.shadowRaysSkipped);
  }
  return 0;
}

}  // namespace

void AddRenderCommand(CLI::App& root, Action& action) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* c =
      root.add_subcommand("render", "Render a scene file to an image (and optional id/shadow/depth/normal images)");
  c->add_option(
       "scene", args->scene,
       "Scene file (JSON, see docs/file-formats.md); a conditions file of `recognize` renders too (its search, "
       "psf and camera_response are ignored)")
      ->required();
  c->add_option("--add-object", args->addObjects,
                "MODEL.json@x,y[,azimuth_deg]: also place this model on the ground at (x, y) m, turned by the "
                "azimuth (repeatable; after the file's objects)");
  c->add_option("-o,--output", args->out,
                "Output image: .exr (linear float radiance), .png or .tif (sRGB, 8 or 16 bit), .jpg (sRGB, 8 bit, "
                "quality 95)")
      ->required();
  c->add_option("--width", args->width, "Override the image width (the field of view is kept)")
      ->check(CLI::Range(1, kMaxCameraSide));
  c->add_option("--height", args->height, "Override the image height")->check(CLI::Range(1, kMaxCameraSide));
  c->add_option("--id", args->id, "Object-id image, 16-bit PNG: 0 nothing, 1 ground, 2+i objects[i]");
  c->add_option("--shadow", args->shadow,
                "Shadow mask, 8-bit PNG: 255 where the visible point gets no direct sunlight");
  c->add_option("--depth", args->depth, "Distance along the ray, float EXR (inf where nothing is hit)");
  c->add_option("--normal", args->normal, "Unit normal facing the viewer, float EXR (x, y, z)");
  c->add_option("--bit-depth", args->bits, "Bits per channel of a .png/.tif output: 8 (default) or 16 (a .jpg is 8)")
      ->check(CLI::IsMember({8, 16}));
  c->add_option("--roi", args->roi, "Render only the window x,y,w,h of the camera image")->delimiter(',')->expected(4);
  c->add_option("--step", args->step, "Sample every k-th receptor (a pyramid level: k = 2^level)")
      ->check(CLI::Range(1, 64));
  AddThreadsOption(c, args->threads, "Worker threads (0: all cores); the image is identical for any count");
  c->add_flag("-q,--quiet", args->quiet, "Print nothing on success");
  c->callback([args, &action] { action = [args] { return RunRender(*args); }; });
}

}  // namespace etalon::app
