// Running Blender on an exported script, and reading back what it wrote.
#include <fmt/format.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "etalon/core/error.h"
#include "etalon/core/image_io.h"
#include "etalon/datasets_synth/cycles_export.h"
#include "external_process.h"

namespace etalon::cycles {

bool BlenderAvailable() { return synth::ProgramOnPath("blender"); }

CyclesRunResult RunBlender(const std::string& scriptFile, const std::string& workDir) {
  CyclesRunResult r;
  r.logFile = workDir + "/blender.log";
  // HOME in the scratch directory: Blender leaves nothing in the user's configuration.
  const std::string cmd = fmt::format(
      "cd {0} && HOME={0} blender -b --factory-startup -noaudio --python-exit-code 3 --python {1} > {2} 2>&1",
      synth::ShellQuote(workDir), synth::ShellQuote(scriptFile), synth::ShellQuote(r.logFile));
  const synth::CommandResult run = synth::RunShellCommand(cmd);
  r.exitCode = run.exitCode;
  r.wallSeconds = run.wallSeconds;
  const std::string log = synth::ReadLog(r.logFile);
  // The script's own error line, else Blender's last error, else its last line (its exit chatter skipped).
  r.lastMessage = synth::LastLine(log, [](const std::string& l) { return l.rfind("etalon-cycles: error:", 0) == 0; });
  if (r.lastMessage.empty())
    r.lastMessage = synth::LastLine(log, [](const std::string& l) {
      return (l.find("Error") != std::string::npos || l.find("error") != std::string::npos) &&
             l.find("Not freed memory") == std::string::npos;
    });
  if (r.lastMessage.empty())
    r.lastMessage = synth::LastLine(log, [](const std::string& l) { return l != "Blender quit"; });
  return r;
}

cv::Mat ReadCyclesRadiance(const std::string& photoFile) {
  cv::Mat img = ReadImage(photoFile);
  if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_RGBA2RGB);
  if (img.channels() != 3) throw InputError(photoFile, "", "expected an RGB radiance image from Cycles");
  return img;
}

cv::Mat ReadCyclesIds(const std::string& indexFile) {
  const cv::Mat img = ReadImage(indexFile);
  cv::Mat ids(img.size(), CV_16U);
  const int channels = img.channels();
  for (int y = 0; y < img.rows; ++y) {
    const float* row = img.ptr<float>(y);
    for (int x = 0; x < img.cols; ++x) {
      const double v = row[x * channels];
      if (!(v >= 0 && v < 65536)) throw InputError(indexFile, "", fmt::format("object index {} at ({}, {})", v, x, y));
      ids.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(std::lround(v));
    }
  }
  return ids;
}

}  // namespace etalon::cycles
