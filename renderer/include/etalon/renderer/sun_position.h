// Topocentric sun position by the NREL Solar Position Algorithm (SPA): I. Reda and A. Andreas, "Solar
// Position Algorithm for Solar Radiation Applications", NREL/TP-560-34302 (2003, rev. 2008); Solar Energy
// 76(5), 577-589 (2004). Stated uncertainty +/-0.0003 degrees for years -2000..6000.
//
// Why SPA and not a short formula: the renderer's shadows and sky are compared with photographs, where a
// 0.01-degree error of the sun is already a visible shift of a long shadow edge; SPA is the standard
// reference that solar-energy tools are validated against. docs/sun.md gives the measured accuracy.
#pragma once

#include <glm/vec3.hpp>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "etalon/core/datetime.h"

namespace etalon {

// Sun's angular radius (degrees) and the refraction at the horizon (degrees) that SPA uses to decide
// whether the sun's upper limb can be visible; refraction is applied only above -(sum), see eq. 42.
inline constexpr double kSpaSunRadiusDeg = 0.26667;
inline constexpr double kSpaHorizonRefractionDeg = 0.5667;

// Where on Earth and in what air the sun is seen from.
struct SunObserver {
  double latitude_deg = std::numeric_limits<double>::quiet_NaN();   // geodetic, north positive; unset = invalid
  double longitude_deg = std::numeric_limits<double>::quiet_NaN();  // east positive; unset = invalid
  double elevation_m = 0;         // above the reference ellipsoid (enters the parallax, eqs. 35-36)
  double pressure_hpa = 1013.25;  // local (not sea-level) pressure; 0 disables refraction
  double temperature_c = 15;      // air temperature at the observer
};

struct SunPosition {
  double azimuth_deg;             // clockwise from north, [0, 360)
  double elevation_deg;           // topocentric, with refraction when pressure > 0
  double zenith_deg;              // 90 - elevation_deg
  double geometricElevation_deg;  // topocentric, no refraction
  double geometricZenith_deg;
  double equationOfTime_min;  // apparent minus mean solar time, [-20, 20] min (SPA appendix A.1)
  double julianDay;           // UT, including delta_ut1
  // Unit vector towards the sun in the scene frame X east, Y north, Z up:
  // (sin A cos h, cos A cos h, sin h) with the apparent (refracted) elevation h.
  glm::dvec3 direction;
  // Intermediate results that callers may need (irradiance scales with 1/R^2) or want to check.
  double earthSunDistance_au;         // R, eq. 11 applied to the R terms
  double topocentricDeclination_deg;  // delta', eq. 39
  double topocentricHourAngle_deg;    // H', eq. 40, [0, 360)
  double deltaT_s;                    // TT - UT actually used
};

// How the fields of SunObserver are named in error messages (a JSON path or a command-line flag).
struct SunObserverNames {
  std::string latitude = "latitude_deg";
  std::string longitude = "longitude_deg";
  std::string elevation = "elevation_m";
  std::string pressure = "pressure_hpa";
  std::string temperature = "temperature_c";
};

// Throws InputError("", <name>, problem) for the first field that is non-finite or out of range:
// latitude [-90, 90], longitude [-180, 180], elevation [-6500000 (SPA's limit), 36000000] m, pressure [0, 5000] hPa,
// temperature [-100, 100] C.
void ValidateSunObserver(const SunObserver& observer, const SunObserverNames& names);
// Same, naming fields path_prefix + "latitude_deg" etc.; e.g. prefix "sun." gives "sun.latitude_deg".
void ValidateSunObserver(const SunObserver& observer, std::string_view path_prefix);

// The sun as seen by `observer` at instant `t` (UTC).
//   deltaT_s: TT - UT in seconds; DeltaTSeconds(DecimalYear(t)) when not given. It only moves the
//     ephemeris time, so 1 s of error moves the sun by ~1e-5 degrees.
//   deltaUt1_s: UT1 - UTC in seconds (|x| < 0.9 s by the definition of UTC), published by the IERS;
//     0 costs at most ~0.004 degrees of hour angle.
// Validates the observer (names as ValidateSunObserver with an empty prefix), |deltaT_s| <= 86400 s,
// |deltaUt1_s| < 1 s and the year range -2000..6000 of SPA; violations throw InputError.
SunPosition ComputeSunPosition(const UtcTime& t, const SunObserver& observer,
                               std::optional<double> deltaT_s = std::nullopt, double deltaUt1_s = 0);

// TT - UT in seconds for a fractional year: the polynomial model of F. Espenak and J. Meeus, "Five
// Millennium Canon of Solar Eclipses: -1999 to +3000", NASA/TP-2006-214141 (also on NASA's eclipse web
// site), with the long-term parabola -20 + 32 u^2 (u = (year - 1820) / 100) outside -500..2150.
// Observed values differ from it by ~2-4 s in 2015-2025, irrelevant here (see deltaT_s above).
double DeltaTSeconds(double decimalYear);

}  // namespace etalon
