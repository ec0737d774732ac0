// Backward ray tracing of a scene (ch. 3): visible points, then shading with shadows (§3.3.3).
//
// Rendering is split in two so that a fixed view can be re-lit (a new sun position) without tracing the
// primary rays again: TraceVisible() finds what every receptor sees; Shade() lights those points.
// Both work on a window of the camera image (a region of interest) sampled every `step`-th receptor, so
// a reference costs only what the correlation needs (pyramid level k uses step 2^k).
#pragma once

#include "etalon/renderer/render_options.h"
#include "etalon/renderer/render_output.h"
#include "etalon/renderer/render_stats.h"
#include "etalon/renderer/render_window.h"
#include "etalon/renderer/scene.h"
#include "etalon/renderer/surface_sample.h"

namespace etalon {

VisibleSurfaces TraceVisible(const Scene& scene, const RenderWindow& window, const RenderOptions& options = {});
ShadedImage Shade(const Scene& scene, const Lighting& lighting, const VisibleSurfaces& visible,
                  const RenderOptions& options = {});
// Shade before the camera's optics: the radiance leaving the visible surfaces towards the camera, without
// `camera.optics` (Shade = ShadeSurfaces, then ApplyCameraOptics over the window). For samples that are not
// a window's receptors (the reference synthesiser's nodes), which apply CameraOpticsFactorAt themselves.
ShadedImage ShadeSurfaces(const Scene& scene, const Lighting& lighting, const VisibleSurfaces& visible,
                          const RenderOptions& options = {});
RenderOutput Render(const Scene& scene, const RenderWindow& window, const RenderOptions& options = {});
inline RenderOutput Render(const Scene& scene) { return Render(scene, RenderWindow::Full(scene.camera)); }

// The display scale of RenderSettings::exposure = 0: a white Lambert surface facing the sun (plus the
// full sky) maps to 1.
double AutoExposure(const Lighting& lighting);

// First visible point along an arbitrary ray (for tools and tests): the sample it would produce.
SurfaceSample TraceRay(const Scene& scene, const Ray& ray);

}  // namespace etalon
