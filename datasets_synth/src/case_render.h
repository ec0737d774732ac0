// Rendering a synthetic case (private to datasets_synth): etalon in strips, or POV-Ray with radiosity.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "etalon/renderer/render_output.h"
#include "etalon/renderer/scene.h"

namespace etalon::synth {

// Renders the scene in horizontal strips (identical to one full render: pixels are independent).
RenderOutput RenderStrips(const Scene& scene, int threads);

// The case's scene rendered by POV-Ray with radiosity (SynthOptions::povray): linear radiance, CV_32FC3, the
// same units as etalon's RenderOutput::radiance. Works in a temporary directory under /tmp (POV-Ray's I/O
// restrictions allow it), removed afterwards.
cv::Mat RenderWithPovray(const Scene& scene, int supersample, const std::string& id);

}  // namespace etalon::synth
