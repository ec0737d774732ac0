// `etalon demo conveyor|landing [--out DIR] …`: the two applications of §6.2 on embedded defaults
// (apps/demo, docs/demos.md).
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.h"
#include "etalon/core/error.h"
#include "etalon/demo/conveyor.h"
#include "etalon/demo/landing.h"
#include "search_options.h"

namespace etalon::app {
namespace {

struct DemoArgs {
  demo::ConveyorOptions conveyor;
  demo::LandingOptions landing;
  bool noPictures = false, quiet = false, noSurroundings = false;
  int threads = 0;
};

// Prints to stdout unless quiet (the result files are written either way); --threads bounds the workers.
int RunWith(const DemoArgs& a, auto&& run) {
  const ThreadLimit threadLimit(a.threads);
  std::ostringstream sink;
  run(a.quiet ? static_cast<std::ostream&>(sink) : std::cout);
  return 0;
}

}  // namespace

void AddDemoCommand(CLI::App& root, Action& action) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* demo = root.add_subcommand("demo", "Run an application of §6.2 on embedded defaults: conveyor or landing");
  // `etalon demo` alone names the choices (CLI11 alone would only say a subcommand is required; a word that
  // names no demo is reported by CLI11 as an unexpected argument).
  demo->require_subcommand(0, 1);
  demo->callback([demo, &action] {
    if (!demo->get_subcommands().empty()) return;
    action = []() -> int {
      throw InputError("", "demo", "name the demo to run: conveyor or landing (see etalon demo --help)");
    };
  });

  CLI::App* c = demo->add_subcommand(
      "conveyor", "Conveyor-robot cell: recognise a stream of parts on a belt, print grasp commands");
  demo::ConveyorOptions& co = args->conveyor;
  c->add_option("--out", co.outDir, "Output directory (default out/conveyor; created when missing)");
  c->add_option("--parts", co.parts, "Parts in the stream (default 50)");
  c->add_option("--seed", co.seed, "Seed of the stream (default 1)");
  c->add_option("--models", co.modelFiles, "Part models (default: every models/parts/*.json)")->expected(1, -1);
  c->add_option("--image-px", co.image_px, "Square image size, px (default 384)");
  c->add_option("--mm-per-px", co.mmPerPx, "Belt sampling at the image centre, mm per pixel (default 0.5)");
  c->add_option("--camera-height", co.cameraHeight_m, "Camera height above the belt, m (default 0.6)");
  c->add_flag("--no-pictures", args->noPictures, "Write only grasps.jsonl and summary.json");
  AddThreadsOption(c, args->threads, "Worker threads (0: all cores, the default)");
  c->add_flag("-q,--quiet", args->quiet, "Print nothing");
  c->callback([args, &action] {
    action = [args] {
      args->conveyor.pictures = !args->noPictures;
      return RunWith(*args, [&](std::ostream& log) { demo::RunConveyor(args->conveyor, log); });
    };
  });

  CLI::App* l = demo->add_subcommand(
      "landing", "Landing approach: position fixes on a landmark power plant along a 3° glide path");
  demo::LandingOptions& lo = args->landing;
  l->add_option("--out", lo.outDir, "Output directory (default out/landing; created when missing)");
  l->add_option("--frames", lo.frames, "Frames along the approach (default 10)");
  l->add_option("--seed", lo.seed, "Seed of the true and prior positions (default 1)");
  l->add_option("--landmark", lo.landmarkFile, "Landmark model (default models/landmarks/power_plant.json)");
  l->add_option("--surroundings", lo.surroundingsFile,
                "The site's other buildings, in the landmark's frame: in the photo and, as fixed content, in the "
                "conditions (default models/landmarks/power_plant_surroundings.json with the default landmark)");
  l->add_flag("--no-surroundings", args->noSurroundings, "The landmark alone on the ground (no other buildings)");
  l->add_option("--from-m", lo.fromDistance_m, "Distance to the threshold at the first frame, m (default 6000)");
  l->add_option("--to-m", lo.toDistance_m, "Distance to the threshold at the last frame, m (default 1500)");
  l->add_option("--width", lo.width_px, "Image width, px; the height is 3/4 of it (default 800)");
  l->add_flag("--no-pictures", args->noPictures, "Write only fixes.jsonl and summary.json");
  AddThreadsOption(l, args->threads, "Worker threads (0: all cores, the default)");
  l->add_flag("-q,--quiet", args->quiet, "Print nothing");
  l->callback([args, &action] {
    action = [args] {
      args->landing.pictures = !args->noPictures;
      args->landing.surroundings = !args->noSurroundings;
      return RunWith(*args, [&](std::ostream& log) { demo::RunLanding(args->landing, log); });
    };
  });
}

}  // namespace etalon::app
