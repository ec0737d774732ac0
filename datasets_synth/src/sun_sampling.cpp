#include "sun_sampling.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "etalon/core/datetime.h"
#include "etalon/core/error.h"
#include "etalon/renderer/sun_position.h"

namespace etalon {

void CivilFromDays(std::int64_t days, int& year, int& month, int& day) {
  // H. Hinnant, "chrono-Compatible Low-Level Date Algorithms" (civil_from_days).
  const std::int64_t z = days + 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const std::int64_t doe = z - era * 146097;
  const std::int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const std::int64_t mp = (5 * doy + 2) / 153;
  day = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  month = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  year = static_cast<int>(yoe + era * 400 + (month <= 2 ? 1 : 0));
}

PlaceTimeSun DrawPlaceTimeSun(double target, Rng& rng) {
  constexpr int kStep = 1800, kSamples = 86400 / kStep;
  for (int attempt = 0; attempt < 100000; ++attempt) {
    SunObserver obs;
    obs.latitude_deg = std::round(rng.Uniform(-60.0, 60.0) * 1e4) / 1e4;
    obs.longitude_deg = std::round(rng.Uniform(-180.0, 180.0) * 1e4) / 1e4;
    const int offsetH = std::clamp(static_cast<int>(std::lround(obs.longitude_deg / 15.0)), -12, 14);
    const int year = rng.UniformInt(2000, 2035);
    const int month = rng.UniformInt(1, 12);
    const int day = rng.UniformInt(1, DaysInMonth(year, month));
    const std::int64_t midnight = DaysFromCivil(year, month, day) * 86400 - std::int64_t{offsetH} * 3600;
    auto elevation = [&](std::int64_t t) { return ComputeSunPosition(UtcTime{t, 0.0}, obs).elevation_deg - target; };
    std::vector<double> e(kSamples + 1);
    for (int i = 0; i <= kSamples; ++i) e[static_cast<size_t>(i)] = elevation(midnight + std::int64_t{i} * kStep);
    std::vector<int> crossings;
    for (int i = 0; i < kSamples; ++i)
      if ((e[static_cast<size_t>(i)] < 0) != (e[static_cast<size_t>(i) + 1] < 0)) crossings.push_back(i);
    if (crossings.empty()) continue;
    const int i = crossings[static_cast<size_t>(rng.UniformInt(0, static_cast<int>(crossings.size()) - 1))];
    // Bisect on whole seconds: lo and hi keep opposite signs.
    std::int64_t lo = midnight + std::int64_t{i} * kStep, hi = lo + kStep;
    double elo = e[static_cast<size_t>(i)];
    while (hi - lo > 1) {
      const std::int64_t mid = lo + (hi - lo) / 2;
      const double em = elevation(mid);
      if ((em < 0) == (elo < 0)) {
        lo = mid;
        elo = em;
      } else {
        hi = mid;
      }
    }
    const std::int64_t t = std::fabs(elo) <= std::fabs(elevation(hi)) ? lo : hi;
    const std::int64_t local = t + std::int64_t{offsetH} * 3600;
    const std::int64_t days = (local >= 0 ? local : local - 86399) / 86400;
    const std::int64_t sod = local - days * 86400;
    int y = 0, m = 0, d = 0;
    CivilFromDays(days, y, m, d);
    PlaceTimeSun s;
    s.latitude_deg = obs.latitude_deg;
    s.longitude_deg = obs.longitude_deg;
    s.time = fmt::format("{:04d}-{:02d}-{:02d}T{:02d}:{:02d}:{:02d}{}{:02d}:00", y, m, d, sod / 3600, (sod / 60) % 60,
                         sod % 60, offsetH < 0 ? '-' : '+', std::abs(offsetH));
    const UtcTime parsed = ParseIso8601(s.time, "sun.time");
    ETALON_CHECK(parsed == (UtcTime{t, 0.0}), "formatted sun time does not parse back to the instant: " + s.time);
    const SunPosition p = ComputeSunPosition(parsed, obs);
    s.elevation_deg = p.elevation_deg;
    s.azimuth_deg = p.azimuth_deg;
    return s;
  }
  ETALON_CHECK(false, fmt::format("no place and time found with sun elevation {}", target));
  return {};
}

}  // namespace etalon
