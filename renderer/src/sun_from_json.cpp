#include "sun_from_json.h"

#include "etalon/renderer/sun_position.h"

namespace etalon {

SunSpec SunFromPlaceAndTime(const JsonReader& j) {
  j.CheckKeys({"latitude_deg", "longitude_deg", "time", "elevation_m", "pressure_hpa", "temperature_c"});
  SunObserver obs;
  obs.latitude_deg = j["latitude_deg"].Number();
  obs.longitude_deg = j["longitude_deg"].Number();
  obs.elevation_m = j.Number("elevation_m", 0.0);
  obs.pressure_hpa = j.Number("pressure_hpa", 1013.25);
  obs.temperature_c = j.Number("temperature_c", 15.0);
  const std::string prefix = j.path().empty() ? "" : j.path() + ".";
  try {
    ValidateSunObserver(obs, prefix);  // before the time is read: the first problem is reported first
    return SunFromPlaceAndTime(obs, j["time"].String(), prefix);
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(j.file(), e.jsonPath(), e.problem());
  }
}

}  // namespace etalon
