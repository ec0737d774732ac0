#include "etalon/renderer/stage.h"

namespace etalon {

Stage BuildStage(const SceneDescription& d) {
  Stage s;
  s.camera = Camera(d.camera);
  s.lighting = MakeLighting(d);
  s.ground = d.ground;
  s.settings = d.settings;
  s.optics = d.optics;
  s.clouds = d.clouds;
  s.fixedObjects = d.objects;
  return s;
}

Scene PlaceOnStage(const Stage& stage, std::span<const Placement> placements) {
  Scene s;
  s.camera = stage.camera;
  s.lighting = stage.lighting;
  s.ground = stage.ground;
  s.settings = stage.settings;
  s.optics = stage.optics;
  s.clouds = stage.clouds;
  for (const Placement& p : placements) s.AddObject(*p.model, p.position, p.azimuth_deg);
  for (const PlacedModel& pm : stage.fixedObjects) s.AddObject(*pm.model, pm.position, pm.azimuth_deg);
  s.Finalize();
  return s;
}

Scene BuildScene(const SceneDescription& d) { return PlaceOnStage(BuildStage(d)); }

}  // namespace etalon
