// The sun of a scene description in each of its three forms (scene_description.h).
#include <algorithm>
#include <cmath>

#include "etalon/core/datetime.h"
#include "etalon/renderer/scene_description.h"

namespace etalon {

SunSpec SunFromAngles(double azimuth_deg, double elevation_deg) {
  SunSpec s;
  s.form = SunSpec::Form::kAngles;
  s.azimuth_deg = azimuth_deg;
  s.elevation_deg = elevation_deg;
  const double A = Radians(s.azimuth_deg), h = Radians(s.elevation_deg);
  s.dirToSun = Vec3(std::sin(A) * std::cos(h), std::cos(A) * std::cos(h), std::sin(h));
  return s;
}

SunSpec SunFromDirection(const Vec3& towardsSun) {
  SunSpec s;
  s.form = SunSpec::Form::kDirection;
  s.direction = towardsSun;
  s.dirToSun = glm::normalize(towardsSun);
  s.elevation_deg = Degrees(std::asin(std::clamp(s.dirToSun.z, -1.0, 1.0)));
  s.azimuth_deg = std::fmod(Degrees(std::atan2(s.dirToSun.x, s.dirToSun.y)) + 360.0, 360.0);
  return s;
}

SunSpec SunFromPlaceAndTime(const SunObserver& observer, const std::string& time, const std::string& prefix) {
  ValidateSunObserver(observer, prefix);
  const UtcTime t = ParseIso8601(time, prefix + "time");
  const SunPosition p = ComputeSunPosition(t, observer);
  SunSpec s;
  s.form = SunSpec::Form::kPlaceTime;
  s.observer = observer;
  s.time = time;
  s.dirToSun = glm::normalize(p.direction);
  s.azimuth_deg = p.azimuth_deg;
  s.elevation_deg = p.elevation_deg;
  return s;
}

}  // namespace etalon
