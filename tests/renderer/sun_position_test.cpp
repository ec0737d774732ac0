#include "etalon/renderer/sun_position.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "etalon/core/error.h"

namespace etalon {
namespace {

nlohmann::json LoadJson(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  return nlohmann::json::parse(in);
}

// Signed smallest difference of two azimuths, so 359.9999 vs 0.0001 is 0.0002, not 359.9998.
double AzimuthDifferenceDeg(double a, double b) { return std::remainder(a - b, 360.0); }

SunObserver Observer(double latitude_deg, double longitude_deg, double elevation_m = 0, double pressure_hpa = 1013.25,
                     double temperature_c = 15) {
  SunObserver o;
  o.latitude_deg = latitude_deg;
  o.longitude_deg = longitude_deg;
  o.elevation_m = elevation_m;
  o.pressure_hpa = pressure_hpa;
  o.temperature_c = temperature_c;
  return o;
}

// ---------------------------------------------------------------------------------------------------------------
// 1. The published SPA test case (Reda & Andreas 2008, Table A5.1 and the spa_tester output).
//
// Tolerance: the published figures are rounded to 6 decimals, so the true SPA values lie within 5e-7 of them
// and no tighter check is honest; 1e-9 more allows for operation order differing from NREL's C code (we
// measure ~1e-10 against the 10-digit intermediates below). Measured: zenith 2.4e-8, azimuth 4.9e-7,
// geometric elevation 9.6e-8 degrees.
constexpr double kPublishedRounding = 5e-7;
constexpr double kSpaTolerance = kPublishedRounding + 1e-9;

TEST(SunPosition, NrelPublishedTestVector) {
  const nlohmann::json spa = LoadJson(ETALON_SOURCE_DIR "/tests/data/sun_spa_test.json");
  const nlohmann::json& in = spa.at("input");
  const nlohmann::json& expected = spa.at("expected");
  const UtcTime t = ParseIso8601(in.at("time").get<std::string>());
  const SunObserver obs = Observer(in.at("latitude_deg"), in.at("longitude_deg"), in.at("elevation_m"),
                                   in.at("pressure_hpa"), in.at("temperature_c"));
  ASSERT_EQ(in.at("atmospheric_refraction_deg").get<double>(), kSpaHorizonRefractionDeg);
  const SunPosition p =
      ComputeSunPosition(t, obs, in.at("delta_t_s").get<double>(), in.at("delta_ut1_s").get<double>());

  const double zenith_error = std::fabs(p.zenith_deg - expected.at("zenith_deg").get<double>());
  const double azimuth_error = std::fabs(AzimuthDifferenceDeg(p.azimuth_deg, expected.at("azimuth_deg")));
  const double elevation_error =
      std::fabs(p.geometricElevation_deg - expected.at("topocentric_elevation_no_refraction_deg").get<double>());
  std::printf(
      "[ SPA ] zenith error %.2e deg, azimuth error %.2e deg, geometric elevation error %.2e deg "
      "(published values rounded to 1e-6)\n",
      zenith_error, azimuth_error, elevation_error);
  RecordProperty("spa_zenith_error_deg", std::to_string(zenith_error));
  RecordProperty("spa_azimuth_error_deg", std::to_string(azimuth_error));

  EXPECT_NEAR(p.julianDay, expected.at("julian_day").get<double>(), kPublishedRounding + 1e-9);
  EXPECT_LE(zenith_error, kSpaTolerance);
  EXPECT_LE(azimuth_error, kSpaTolerance);
  EXPECT_LE(elevation_error, kSpaTolerance);
  // Published to 2 decimals.
  EXPECT_NEAR(p.equationOfTime_min, expected.at("equation_of_time_min").get<double>(), 0.005 + 1e-9);

  // Intermediate results of the paper's worked example (R printed to 10 decimals, delta' to 6): they pin the
  // R tables and the parallax step separately from the final angles.
  EXPECT_NEAR(p.earthSunDistance_au, 0.9965422974, 5e-11);
  EXPECT_NEAR(p.topocentricDeclination_deg, -9.316179, kSpaTolerance);
  EXPECT_EQ(p.deltaT_s, 67.0);
}

// ---------------------------------------------------------------------------------------------------------------
// 2. The PyEphem reference table (VSOP87 at full precision, its own Delta T and refraction model).
//
// Geometric: within 0.001 deg (SPA claims 0.0003 deg; measured max is printed). Apparent: within 0.005 deg
// where the sun is more than 5 deg up; lower down the two refraction models (SPA: Bennett/Saemundsson;
// PyEphem/libastro: its own formula, which it even applies below the horizon) diverge, which is a property
// of refraction models, not of the ephemeris. Azimuth is skipped where the geometric zenith is below 0.05 deg:
// there a 1e-5 deg shift of the sun moves the azimuth by up to 1e-5 / sin(zenith) degrees (and it is
// undefined at the zenith itself); the table has no such case, the guard is for edited tables.
TEST(SunPosition, MatchesPyEphemReferenceTable) {
  // The comparison itself must not see 359.9999 vs 0.0001 as 360 degrees apart.
  ASSERT_NEAR(AzimuthDifferenceDeg(359.9999, 0.0001), -0.0002, 1e-12);
  ASSERT_NEAR(AzimuthDifferenceDeg(0.0001, 359.9999), 0.0002, 1e-12);
  const nlohmann::json ref = LoadJson(ETALON_SOURCE_DIR "/tests/data/sun_reference.json");
  const nlohmann::json& cases = ref.at("cases");
  ASSERT_GE(cases.size(), 1u);
  double max_geo_zenith = 0, max_geo_azimuth = 0, max_app_zenith = 0, max_app_azimuth = 0;
  int apparent_checked = 0, azimuth_skipped = 0;
  std::string worst_geo;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const nlohmann::json& c = cases[i];
    const std::string label = "case " + std::to_string(i) + " " + c.at("time").get<std::string>();
    const UtcTime t = ParseIso8601(c.at("time").get<std::string>());
    const SunObserver obs = Observer(c.at("latitude_deg"), c.at("longitude_deg"), c.at("elevation_m"),
                                     c.at("pressure_hpa"), c.at("temperature_c"));
    const SunPosition p = ComputeSunPosition(t, obs);
    const double ref_geo_zenith = c.at("geometric").at("zenith_deg");
    const double ref_geo_azimuth = c.at("geometric").at("azimuth_deg");
    const double ref_app_zenith = c.at("apparent").at("zenith_deg");
    const double ref_app_azimuth = c.at("apparent").at("azimuth_deg");

    const double geo_zenith_error = std::fabs(p.geometricZenith_deg - ref_geo_zenith);
    EXPECT_LE(geo_zenith_error, 0.001) << label;
    if (geo_zenith_error > max_geo_zenith) {
      max_geo_zenith = geo_zenith_error;
      worst_geo = label;
    }
    const bool azimuth_defined = ref_geo_zenith >= 0.05;
    if (azimuth_defined) {
      const double geo_azimuth_error = std::fabs(AzimuthDifferenceDeg(p.azimuth_deg, ref_geo_azimuth));
      EXPECT_LE(geo_azimuth_error, 0.001) << label;
      max_geo_azimuth = std::max(max_geo_azimuth, geo_azimuth_error);
    } else {
      ++azimuth_skipped;
    }

    if (90.0 - ref_geo_zenith > 5.0) {
      ++apparent_checked;
      const double app_zenith_error = std::fabs(p.zenith_deg - ref_app_zenith);
      EXPECT_LE(app_zenith_error, 0.005) << label;
      max_app_zenith = std::max(max_app_zenith, app_zenith_error);
      if (azimuth_defined) {
        const double app_azimuth_error = std::fabs(AzimuthDifferenceDeg(p.azimuth_deg, ref_app_azimuth));
        EXPECT_LE(app_azimuth_error, 0.005) << label;
        max_app_azimuth = std::max(max_app_azimuth, app_azimuth_error);
      }
    }

    // Pressure 0 is the geometric position, exactly.
    SunObserver airless = obs;
    airless.pressure_hpa = 0;
    const SunPosition g = ComputeSunPosition(t, airless);
    EXPECT_EQ(g.zenith_deg, p.geometricZenith_deg) << label;
    EXPECT_EQ(g.elevation_deg, g.geometricElevation_deg) << label;
  }
  std::printf(
      "[ PyEphem ] %zu cases: geometric max |dzenith| %.2e deg (%s), max |dazimuth| %.2e deg; "
      "apparent (%d cases above 5 deg) max |dzenith| %.2e deg, max |dazimuth| %.2e deg; "
      "azimuth skipped near zenith: %d\n",
      cases.size(), max_geo_zenith, worst_geo.c_str(), max_geo_azimuth, apparent_checked, max_app_zenith,
      max_app_azimuth, azimuth_skipped);
  RecordProperty("pyephem_geometric_max_zenith_error_deg", std::to_string(max_geo_zenith));
  RecordProperty("pyephem_geometric_max_azimuth_error_deg", std::to_string(max_geo_azimuth));
  RecordProperty("pyephem_apparent_max_zenith_error_deg", std::to_string(max_app_zenith));
  RecordProperty("pyephem_apparent_max_azimuth_error_deg", std::to_string(max_app_azimuth));
  EXPECT_GT(apparent_checked, 0);
}

// ---------------------------------------------------------------------------------------------------------------
// 3. Properties and edges.

TEST(SunPosition, PolarDayAndPolarNight) {
  // At 89.9 deg the sun circles at ~elevation = declination (+-0.1 deg): up all day at the June solstice in
  // the north, down all day in the south, and the reverse in December.
  for (int hour = 0; hour < 24; hour += 2) {
    char june[64], december[64];
    std::snprintf(june, sizeof june, "2021-06-21T%02d:00:00Z", hour);
    std::snprintf(december, sizeof december, "2021-12-21T%02d:00:00Z", hour);
    for (double longitude : {-120.0, 0.0, 75.0}) {
      const SunPosition north_june = ComputeSunPosition(ParseIso8601(june), Observer(89.9, longitude));
      const SunPosition south_june = ComputeSunPosition(ParseIso8601(june), Observer(-89.9, longitude));
      const SunPosition north_dec = ComputeSunPosition(ParseIso8601(december), Observer(89.9, longitude));
      const SunPosition south_dec = ComputeSunPosition(ParseIso8601(december), Observer(-89.9, longitude));
      EXPECT_GT(north_june.geometricElevation_deg, 23.2) << june;
      EXPECT_LT(north_june.geometricElevation_deg, 23.6) << june;
      EXPECT_LT(south_june.elevation_deg, -23.2) << june;
      EXPECT_GT(south_dec.geometricElevation_deg, 23.2) << december;
      EXPECT_LT(north_dec.elevation_deg, -23.2) << december;
    }
  }
  // At the pole itself the formulas stay finite (azimuth is then a convention, not a direction).
  const SunPosition pole = ComputeSunPosition(ParseIso8601("2021-06-21T12:00:00Z"), Observer(90.0, 0.0));
  EXPECT_TRUE(std::isfinite(pole.azimuth_deg));
  EXPECT_NEAR(pole.geometricElevation_deg, pole.topocentricDeclination_deg, 1e-9);
}

TEST(SunPosition, DateLineLongitudesAgree) {
  for (const char* time : {"2003-10-17T19:30:30Z", "1950-01-01T00:00:00Z", "2049-07-01T23:59:59Z"}) {
    const UtcTime t = ParseIso8601(time);
    for (double latitude : {-60.0, 0.0, 13.0, 71.0}) {
      const SunPosition east = ComputeSunPosition(t, Observer(latitude, 180.0));
      const SunPosition west = ComputeSunPosition(t, Observer(latitude, -180.0));
      // Not bit-identical: H = nu + sigma - alpha rounds differently for sigma = +-180 (eq. 32).
      EXPECT_NEAR(east.zenith_deg, west.zenith_deg, 1e-10) << time;
      EXPECT_NEAR(AzimuthDifferenceDeg(east.azimuth_deg, west.azimuth_deg), 0.0, 1e-10) << time;
    }
  }
}

TEST(SunPosition, SameInstantWithDifferentOffsetsIsBitIdentical) {
  // A DST switch changes the offset, never the instant.
  const SunObserver obs = Observer(48.1372, 11.5756, 519, 950, 20);
  const SunPosition a = ComputeSunPosition(ParseIso8601("2021-03-28T01:59:59.5+01:00"), obs);  // CET
  const SunPosition b = ComputeSunPosition(ParseIso8601("2021-03-28T02:59:59.5+02:00"), obs);  // CEST
  const SunPosition c = ComputeSunPosition(ParseIso8601("2021-03-28T00:59:59.5Z"), obs);
  const SunPosition d = ComputeSunPosition(ParseIso8601("2021-03-27T14:59:59.5-10:00"), obs);
  for (const SunPosition* p : {&b, &c, &d}) {
    EXPECT_EQ(p->azimuth_deg, a.azimuth_deg);
    EXPECT_EQ(p->zenith_deg, a.zenith_deg);
    EXPECT_EQ(p->elevation_deg, a.elevation_deg);
    EXPECT_EQ(p->julianDay, a.julianDay);
    EXPECT_EQ(p->equationOfTime_min, a.equationOfTime_min);
    EXPECT_EQ(p->direction, a.direction);
  }
}

TEST(SunPosition, DateLineOffsetsAndAutumnDstFallback) {
  // Across the date line the local dates differ by a day for one instant: Kiribati (+14:00) and Baker
  // Island (-12:00) at the same UTC instant give the same sun, bit for bit.
  const SunObserver pacific = Observer(1.87, -157.4);
  const SunPosition kiribati = ComputeSunPosition(ParseIso8601("2021-06-22T02:00:00+14:00"), pacific);
  const SunPosition baker = ComputeSunPosition(ParseIso8601("2021-06-21T00:00:00-12:00"), pacific);
  const SunPosition utc = ComputeSunPosition(ParseIso8601("2021-06-21T12:00:00Z"), pacific);
  EXPECT_EQ(kiribati.zenith_deg, utc.zenith_deg);
  EXPECT_EQ(baker.azimuth_deg, utc.azimuth_deg);
  EXPECT_EQ(baker.julianDay, kiribati.julianDay);
  // The autumn DST fallback repeats 02:30 local time: CEST (+02:00) and CET (+01:00) are one hour apart.
  const SunObserver munich = Observer(48.1372, 11.5756);
  const SunPosition cest = ComputeSunPosition(ParseIso8601("2021-10-31T02:30:00+02:00"), munich);
  const SunPosition cet = ComputeSunPosition(ParseIso8601("2021-10-31T02:30:00+01:00"), munich);
  EXPECT_NEAR((cet.julianDay - cest.julianDay) * 24.0, 1.0, 1e-7);  // the ulp of a Julian day is 5e-10 d
  EXPECT_LT(cest.elevation_deg, 0.0);                               // night either way
  EXPECT_LT(cet.elevation_deg, 0.0);
}

TEST(SunPosition, LeapDaysAndTheEndsOf1900To2100) {
  EXPECT_NO_THROW(ComputeSunPosition(ParseIso8601("2000-02-29T12:00:00Z"), Observer(0, 0)));
  EXPECT_THROW(ParseIso8601("1900-02-29T12:00:00Z"), InputError);
  EXPECT_THROW(ParseIso8601("2100-02-29T12:00:00Z"), InputError);
  // Noon elevation at the equinoxes of 1900 and 2100: the sun crosses the equator within a day, so at
  // Greenwich on the equator the noon sun is within ~0.5 deg of the zenith (declination moves 0.4 deg/day).
  for (const char* time :
       {"1900-03-21T12:07:00Z", "2100-03-20T12:07:00Z", "1900-09-23T11:52:00Z", "2100-09-22T11:52:00Z"}) {
    const SunPosition p = ComputeSunPosition(ParseIso8601(time), Observer(0, 0));
    EXPECT_LT(p.geometricZenith_deg, 0.6) << time;
    EXPECT_GT(p.equationOfTime_min, -16.5) << time;
    EXPECT_LT(p.equationOfTime_min, 16.5) << time;
  }
  // Solstices: declination at its extreme, +-23.44 deg (the obliquity drifts 0.013 deg per century).
  const SunPosition june1900 = ComputeSunPosition(ParseIso8601("1900-06-21T12:00:00Z"), Observer(0, 0));
  const SunPosition dec2100 = ComputeSunPosition(ParseIso8601("2100-12-21T12:00:00Z"), Observer(0, 0));
  EXPECT_NEAR(june1900.topocentricDeclination_deg, 23.45, 0.02);
  EXPECT_NEAR(dec2100.topocentricDeclination_deg, -23.43, 0.02);
}

// Local apparent noon from the equation of time: hour angle 0 at UT = 12 h - longitude/15 - EoT(noon). The EoT
// changes by up to 30 s per day, so it is re-evaluated at the estimate (two fixed-point steps).
UtcTime ApparentNoon(const std::string& date, double longitude_deg) {
  const UtcTime midday = ParseIso8601(date + "T12:00:00Z");
  UtcTime t = midday;
  for (int iteration = 0; iteration < 3; ++iteration) {
    const double eot_min = ComputeSunPosition(t, Observer(0, longitude_deg)).equationOfTime_min;
    const double offset_s = -longitude_deg * 240.0 - eot_min * 60.0;
    t = midday;
    t.unixSeconds += static_cast<std::int64_t>(std::floor(offset_s));
    t.fraction_s = offset_s - std::floor(offset_s);
  }
  return t;
}

double SignedDegrees(double deg_0_360) { return deg_0_360 > 180 ? deg_0_360 - 360 : deg_0_360; }

TEST(SunPosition, NoonSunIsNorthInTheSouthAndSouthInTheNorth) {
  struct Place {
    double latitude_deg, longitude_deg;
  };
  // All outside the tropics, so the noon sun never crosses the zenith.
  for (const char* date : {"2021-01-15", "2021-03-20", "2021-06-21", "2021-12-21"}) {
    for (const Place place :
         {Place{-33.8688, 151.2093}, Place{-54.8, -68.3}, Place{-34.6, -58.4}, Place{-77.85, 166.67}}) {
      const UtcTime noon = ApparentNoon(date, place.longitude_deg);
      const SunPosition p = ComputeSunPosition(noon, Observer(place.latitude_deg, place.longitude_deg));
      // Left over: the topocentric parallax in right ascension (eq. 37, < 0.0025 deg) and the EoT model.
      EXPECT_NEAR(SignedDegrees(p.topocentricHourAngle_deg), 0.0, 0.005) << date << " lat " << place.latitude_deg;
      // An hour-angle error dH moves the azimuth by ~dH cos(delta) / sin(zenith); zenith >= 10 deg here.
      EXPECT_NEAR(AzimuthDifferenceDeg(p.azimuth_deg, 0.0), 0.0, 0.05) << date << " lat " << place.latitude_deg;
      EXPECT_GT(p.direction.y, 0) << date;
      EXPECT_NEAR(p.direction.x, 0.0, 1e-3) << date;
    }
    const UtcTime noon = ApparentNoon(date, 11.58);
    const SunPosition munich = ComputeSunPosition(noon, Observer(48.14, 11.58));
    EXPECT_NEAR(munich.azimuth_deg, 180.0, 0.05) << date;
    EXPECT_LT(munich.direction.y, 0) << date;
  }
}

TEST(SunPosition, DirectionIsUnitAndMatchesAzimuthElevation) {
  const UtcTime t = ParseIso8601("2003-10-17T12:30:30-07:00");
  const SunPosition p = ComputeSunPosition(t, Observer(39.742476, -105.1786, 1830.14, 820, 11), 67.0);
  EXPECT_NEAR(glm::length(p.direction), 1.0, 1e-15);
  EXPECT_NEAR(std::asin(p.direction.z) * 180.0 / 3.14159265358979323846, p.elevation_deg, 1e-12);
  double azimuth = std::atan2(p.direction.x, p.direction.y) * 180.0 / 3.14159265358979323846;
  if (azimuth < 0) azimuth += 360.0;
  EXPECT_NEAR(azimuth, p.azimuth_deg, 1e-12);
  // Afternoon in Colorado in October: the sun is south-south-west, so x < 0 (west) and y < 0 (south).
  EXPECT_LT(p.direction.x, 0);
  EXPECT_LT(p.direction.y, 0);
  EXPECT_GT(p.direction.z, 0);
  EXPECT_DOUBLE_EQ(p.zenith_deg + p.elevation_deg, 90.0);
}

TEST(SunPosition, RefractionFollowsSpa) {
  const UtcTime t = ParseIso8601("2003-10-17T12:30:30-07:00");
  const SunPosition standard = ComputeSunPosition(t, Observer(39.742476, -105.1786, 1830.14));
  const SunPosition none = ComputeSunPosition(t, Observer(39.742476, -105.1786, 1830.14, 0));
  EXPECT_EQ(none.elevation_deg, none.geometricElevation_deg);
  EXPECT_EQ(standard.geometricElevation_deg, none.geometricElevation_deg);
  // Eq. 42 at e0 = 39.87 deg, 1013.25 hPa, 15 C: 0.0199 deg.
  EXPECT_NEAR(standard.elevation_deg - standard.geometricElevation_deg, 0.0199, 0.0002);
  // Below -(0.26667 + 0.5667) deg no refraction is applied (SPA's test on the upper limb).
  const UtcTime night = ParseIso8601("2003-10-17T23:30:30-07:00");
  const SunPosition dark = ComputeSunPosition(night, Observer(39.742476, -105.1786));
  ASSERT_LT(dark.geometricElevation_deg, -(kSpaSunRadiusDeg + kSpaHorizonRefractionDeg));
  EXPECT_EQ(dark.elevation_deg, dark.geometricElevation_deg);
}

TEST(SunPosition, NoNanAnywhereInRange) {
  const std::uint64_t seed = 20240601;
  SCOPED_TRACE(testing::Message() << "seed " << seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> latitude(-90, 90), longitude(-180, 180), elevation(-400, 9000),
      pressure(0, 5000), temperature(-100, 100);
  std::uniform_int_distribution<std::int64_t> seconds(ParseIso8601("1900-01-01T00:00:00Z").unixSeconds,
                                                      ParseIso8601("2100-12-31T23:59:59Z").unixSeconds);
  std::uniform_real_distribution<double> fraction(0, 1);
  auto check = [](const UtcTime& t, const SunObserver& obs) {
    const SunPosition p = ComputeSunPosition(t, obs);
    const double values[] = {p.azimuth_deg,         p.elevation_deg,      p.zenith_deg, p.geometricElevation_deg,
                             p.geometricZenith_deg, p.equationOfTime_min, p.julianDay,  p.direction.x,
                             p.direction.y,         p.direction.z};
    for (double v : values) ASSERT_TRUE(std::isfinite(v)) << FormatIso8601Utc(t) << " lat " << obs.latitude_deg;
    ASSERT_GE(p.azimuth_deg, 0.0);
    ASSERT_LT(p.azimuth_deg, 360.0);
    ASSERT_LE(p.elevation_deg, 90.0);
    ASSERT_GE(p.elevation_deg, -90.0);
    ASSERT_NEAR(glm::length(p.direction), 1.0, 1e-14);
    ASSERT_LE(std::fabs(p.equationOfTime_min), 20.0);
  };
  for (int i = 0; i < 20000; ++i) {
    UtcTime t;
    t.unixSeconds = seconds(rng);
    t.fraction_s = fraction(rng);
    check(t, Observer(latitude(rng), longitude(rng), elevation(rng), pressure(rng), temperature(rng)));
  }
  // The corners of the domain, at noon and midnight of the ends of 1900..2100.
  for (const char* time : {"1900-01-01T00:00:00Z", "2100-12-31T12:00:00Z", "2000-06-21T12:00:00Z"}) {
    for (double lat : {-90.0, 90.0, 0.0}) {
      for (double lon : {-180.0, 180.0}) {
        for (double p : {0.0, 5000.0}) {
          for (double temp : {-100.0, 100.0}) check(ParseIso8601(time), Observer(lat, lon, 0, p, temp));
        }
      }
    }
  }
}

TEST(SunPosition, RejectsOutOfRangeInputWithItsName) {
  const UtcTime t = ParseIso8601("2003-10-17T19:30:30Z");
  auto expect_path = [&](const SunObserver& obs, const std::string& path) {
    try {
      ComputeSunPosition(t, obs);
      ADD_FAILURE() << "expected InputError for " << path;
    } catch (const InputError& e) {
      EXPECT_EQ(e.jsonPath(), path) << e.what();
      EXPECT_EQ(e.file(), "");
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_path(Observer(90.0001, 0), "latitude_deg");
  expect_path(Observer(-91, 0), "latitude_deg");
  expect_path(Observer(nan, 0), "latitude_deg");
  expect_path(SunObserver{}, "latitude_deg");  // unset
  expect_path(Observer(0, 180.5), "longitude_deg");
  expect_path(Observer(0, -inf), "longitude_deg");
  expect_path(Observer(0, 0, nan), "elevation_m");
  expect_path(Observer(0, 0, -7e6), "elevation_m");
  expect_path(Observer(0, 0, 0, -1), "pressure_hpa");
  expect_path(Observer(0, 0, 0, 5001), "pressure_hpa");
  expect_path(Observer(0, 0, 0, inf), "pressure_hpa");
  expect_path(Observer(0, 0, 0, 1000, -101), "temperature_c");
  expect_path(Observer(0, 0, 0, 1000, 100.5), "temperature_c");
  expect_path(Observer(0, 0, 0, 1000, nan), "temperature_c");

  try {
    ValidateSunObserver(Observer(95, 0), "sun.");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.jsonPath(), "sun.latitude_deg");
    EXPECT_NE(e.problem().find("[-90, 90]"), std::string::npos) << e.problem();
  }
  SunObserverNames flags{"--latitude", "--longitude", "--elevation", "--pressure", "--temperature"};
  EXPECT_THROW(ValidateSunObserver(Observer(0, 0, 0, 6000), flags), InputError);
  try {
    ValidateSunObserver(Observer(0, 0, 0, 6000), flags);
  } catch (const InputError& e) {
    EXPECT_EQ(e.jsonPath(), "--pressure");
  }
  EXPECT_NO_THROW(ValidateSunObserver(Observer(-90, 180, 0, 0, -100), flags));
  EXPECT_NO_THROW(ValidateSunObserver(Observer(90, -180, 8848, 5000, 100), flags));

  EXPECT_THROW(ComputeSunPosition(t, Observer(0, 0), nan), InputError);
  EXPECT_THROW(ComputeSunPosition(t, Observer(0, 0), 86401.0), InputError);
  EXPECT_NO_THROW(ComputeSunPosition(t, Observer(0, 0), -86400.0));
  EXPECT_THROW(ComputeSunPosition(t, Observer(0, 0), 67.0, 1.5), InputError);
  UtcTime bad = t;
  bad.fraction_s = nan;
  EXPECT_THROW(ComputeSunPosition(bad, Observer(0, 0)), InputError);
  EXPECT_THROW(ComputeSunPosition(ParseIso8601("6001-01-01T00:00:00Z"), Observer(0, 0)), InputError);
  EXPECT_NO_THROW(ComputeSunPosition(ParseIso8601("6000-12-31T00:00:00Z"), Observer(0, 0)));
  EXPECT_NO_THROW(ComputeSunPosition(ParseIso8601("0001-01-01T00:00:00Z"), Observer(0, 0)));
}

TEST(SunPosition, DeltaTModel) {
  // Anchor values of the Espenak & Meeus polynomials (their constant terms) and observed values nearby.
  EXPECT_NEAR(DeltaTSeconds(1900.0), -2.79, 1e-9);
  EXPECT_NEAR(DeltaTSeconds(1950.0), 29.07, 1e-9);
  EXPECT_NEAR(DeltaTSeconds(1975.0), 45.45, 1e-9);
  EXPECT_NEAR(DeltaTSeconds(2000.0), 63.86, 1e-9);
  EXPECT_NEAR(DeltaTSeconds(2010.0), 62.92 + 3.2217 + 0.5589, 1e-9);
  EXPECT_NEAR(DeltaTSeconds(2003.79), 64.6, 0.2);  // observed 64.5 s; SPA's example uses 67 s (a prediction)
  // The pieces join within 0.3 s (the model's own seams), so no jump in the sun's position either.
  for (double seam : {-500.0, 500.0, 1600.0, 1700.0, 1800.0, 1860.0, 1900.0, 1920.0, 1941.0, 1961.0, 1986.0, 2005.0,
                      2050.0, 2150.0}) {
    EXPECT_NEAR(DeltaTSeconds(seam - 1e-9), DeltaTSeconds(seam), 0.3) << seam;
  }
  // Monotone growth over the modern era.
  EXPECT_LT(DeltaTSeconds(1970), DeltaTSeconds(2020));
}

}  // namespace
}  // namespace etalon
