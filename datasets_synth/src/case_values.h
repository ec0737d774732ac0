// Small helpers of the case generator (private to datasets_synth): values as the files write them.
#pragma once

#include <cmath>

#include "etalon/renderer/camera.h"

namespace etalon::synth {

// Values written to the files are rounded to `decimals` first (readable files), then used as written.
inline double Quantize(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;  // a correctly rounded quotient: prints as the short decimal
}
inline double WrapDeg(double a) {
  a = std::fmod(a, 360.0);
  if (a < 0) a += 360.0;
  return a >= 360.0 ? 0.0 : a;
}

// The camera of a case: at `eye`, looking at belt point `aim`, focal length f_px (given as hfov_deg).
inline CameraSpec MakeCameraSpec(const Vec3& eye, const Vec3& aim, int width, int height, double focal_px) {
  CameraSpec c;
  c.position = eye;
  c.lookAt = aim;
  c.up = Vec3(0, 0, 1);
  c.width = width;
  c.height = height;
  c.hfov_deg = Degrees(2.0 * std::atan(0.5 * width / focal_px));
  return c;
}

}  // namespace etalon::synth
