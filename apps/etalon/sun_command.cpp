// `etalon sun --latitude DEG --longitude DEG --time ISO8601 [...]`: the topocentric sun position (NREL SPA) as
// JSON, the same numbers a scene's {"latitude_deg", "longitude_deg", "time"} sun resolves to (docs/sun.md).
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "commands.h"
#include "etalon/core/datetime.h"
#include "etalon/core/error.h"
#include "etalon/renderer/sun_position.h"
#include "flag_values.h"

namespace etalon::app {
namespace {

// Flags are taken as text and converted here, so a malformed number is an InputError naming the flag (exit 2)
// like every other bad input, rather than a CLI11 conversion error.
struct SunArgs {
  std::string latitude, longitude, time, elevation, pressure, temperature, deltaT, delta_ut1;
  CLI::Option* latitude_opt = nullptr;
  CLI::Option* longitude_opt = nullptr;
  CLI::Option* time_opt = nullptr;
};

std::optional<double> ParseOptionalNumber(const std::string& text, const std::string& flag) {
  if (text.empty()) return std::nullopt;
  return ParseNumber(text, flag);
}

int RunSun(const SunArgs& a) {
  for (const CLI::Option* opt : {a.latitude_opt, a.longitude_opt, a.time_opt}) {
    if (opt->count() == 0) throw InputError("", opt->get_name(), "is required");
  }
  SunObserver observer;
  observer.latitude_deg = ParseNumber(a.latitude, "--latitude");
  observer.longitude_deg = ParseNumber(a.longitude, "--longitude");
  if (const auto v = ParseOptionalNumber(a.elevation, "--elevation")) observer.elevation_m = *v;
  if (const auto v = ParseOptionalNumber(a.pressure, "--pressure")) observer.pressure_hpa = *v;
  if (const auto v = ParseOptionalNumber(a.temperature, "--temperature")) observer.temperature_c = *v;
  ValidateSunObserver(observer,
                      SunObserverNames{"--latitude", "--longitude", "--elevation", "--pressure", "--temperature"});
  const UtcTime t = ParseIso8601(a.time, "--time");
  const std::optional<double> deltaT_s = ParseOptionalNumber(a.deltaT, "--delta-t");
  const double deltaUt1_s = ParseOptionalNumber(a.delta_ut1, "--delta-ut1").value_or(0.0);
  const SunPosition p = [&] {
    try {
      return ComputeSunPosition(t, observer, deltaT_s, deltaUt1_s);
    } catch (const InputError& e) {
      // The library names its arguments; re-label them with the flags the user typed.
      const std::string& path = e.jsonPath();
      const std::string flag = path == "time"          ? "--time"
                               : path == "delta_t_s"   ? "--delta-t"
                               : path == "delta_ut1_s" ? "--delta-ut1"
                                                       : path;
      throw InputError("", flag, e.problem());
    }
  }();

  std::ostringstream out;
  out << std::fixed << std::setprecision(9);
  out << "{\n"
      << "  \"time_utc\": \"" << FormatIso8601Utc(t) << "\",\n"
      << "  \"azimuth_deg\": " << p.azimuth_deg << ",\n"
      << "  \"elevation_deg\": " << p.elevation_deg << ",\n"
      << "  \"zenith_deg\": " << p.zenith_deg << ",\n"
      << "  \"geometric_elevation_deg\": " << p.geometricElevation_deg << ",\n"
      << "  \"geometric_zenith_deg\": " << p.geometricZenith_deg << ",\n"
      << "  \"direction\": [" << p.direction.x << ", " << p.direction.y << ", " << p.direction.z << "],\n"
      << "  \"equation_of_time_min\": " << p.equationOfTime_min << ",\n"
      << "  \"julian_day\": " << p.julianDay << ",\n"
      << "  \"delta_t_s\": " << p.deltaT_s << ",\n"
      << "  \"earth_sun_distance_au\": " << p.earthSunDistance_au << "\n"
      << "}\n";
  std::cout << out.str();
  return 0;
}

}  // namespace

void AddSunCommand(CLI::App& root, Action& action) {
  auto args = std::make_shared<SunArgs>();
  CLI::App* sub = root.add_subcommand(
      "sun",
      "Prints the topocentric sun position (NREL SPA) as JSON: azimuth clockwise from north, elevation with\n"
      "refraction for the given air (standard atmosphere when absent, none with --pressure 0), and the unit\n"
      "direction towards the sun in the scene frame (x east, y north, z up).");
  args->latitude_opt =
      sub->add_option("--latitude", args->latitude, "Geodetic latitude, degrees north (required)")->type_name("DEG");
  args->longitude_opt =
      sub->add_option("--longitude", args->longitude, "Longitude, degrees east (required)")->type_name("DEG");
  args->time_opt =
      sub->add_option("--time", args->time, "ISO 8601 time with UTC offset, e.g. 2003-10-17T12:30:30-07:00 (required)")
          ->type_name("ISO8601");
  sub->add_option("--elevation", args->elevation, "Observer height above the ellipsoid, m (default 0)")->type_name("M");
  sub->add_option("--pressure", args->pressure, "Local air pressure, hPa (default 1013.25; 0 = no refraction)")
      ->type_name("HPA");
  sub->add_option("--temperature", args->temperature, "Air temperature, degrees C (default 15)")->type_name("C");
  sub->add_option("--delta-t", args->deltaT, "TT - UT, s (default: Espenak & Meeus model)")->type_name("S");
  sub->add_option("--delta-ut1", args->delta_ut1, "UT1 - UTC, s (default 0)")->type_name("S");
  sub->callback([args, &action]() { action = [args]() { return RunSun(*args); }; });
}

}  // namespace etalon::app
