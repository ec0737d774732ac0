// Rendering a synthetic case (private to datasets_synth): etalon in strips, POV-Ray with radiosity, or Cycles.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "etalon/datasets_synth/cycles_export.h"
#include "etalon/renderer/render_output.h"
#include "etalon/renderer/scene.h"

namespace etalon::synth {

// Renders the scene in horizontal strips (identical to one full render: pixels are independent).
RenderOutput RenderStrips(const Scene& scene, int threads);

// The case's scene rendered by POV-Ray with radiosity (SynthOptions::povray): linear radiance, CV_32FC3, the
// same units as etalon's RenderOutput::radiance. Works in a temporary directory under /tmp (POV-Ray's I/O
// restrictions allow it), removed afterwards.
cv::Mat RenderWithPovray(const Scene& scene, int supersample, const std::string& id);

// The case's scene path traced by Blender Cycles (SynthOptions::cycles, cycles_export.h): linear radiance
// (CV_32FC3, in the Nishita sky's units, not etalon's) and the object-index pass (CV_16U, etalon's ids). Works in
// a temporary directory under /tmp, removed afterwards; a failure is an InputError naming the case and quoting
// Blender's last message.
struct CyclesRender {
  cv::Mat radiance, id;
};
// The export options of a case's photo: `samples` paths per pixel, one thread, the conditions' τ₀, a seed
// from the set's seed and the case id.
cycles::CyclesExportOptions CyclesCaseOptions(int samples, double tau0, std::uint64_t seed, const std::string& id);
CyclesRender RenderWithCycles(const Scene& scene, const cycles::CyclesExportOptions& options, const std::string& id);

}  // namespace etalon::synth
