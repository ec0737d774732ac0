// NREL SPA (Reda & Andreas, NREL/TP-560-34302, rev. 2008). Equation numbers below are the paper's.
#include "etalon/renderer/sun_position.h"

#include <cmath>
#include <cstdio>
#include <iterator>
#include <optional>
#include <string>

#include "etalon/core/error.h"
#include "etalon/core/math.h"
#include "spa_series.h"

namespace etalon {
namespace {

using detail::Nutation;

double Rad(double deg) { return Radians(deg); }
double Deg(double rad) { return Degrees(rad); }

// [0, 360). fmod is exact, and the final guard catches -tiny + 360 rounding up to 360.
double WrapDegrees(double deg) {
  double r = std::fmod(deg, 360.0);
  if (r < 0) r += 360.0;
  return r >= 360.0 ? 0.0 : r;
}

// Eq. 24: mean obliquity of the ecliptic in arcseconds (Laskar's polynomial), U = JME / 10.
double MeanObliquityArcsec(double jme) {
  const double u = jme / 10.0;
  static constexpr double kCoefficients[] = {84381.448, -4680.93, -1.55, 1999.25, -51.38, -249.67,
                                             -39.05,    7.12,     27.87, 5.79,    2.45};
  double result = 0;
  for (int i = static_cast<int>(std::size(kCoefficients)) - 1; i >= 0; --i) {
    result = result * u + kCoefficients[i];  // Horner
  }
  return result;
}

// Appendix A.1, eq. A1: sun's mean longitude in degrees.
double SunMeanLongitudeDeg(double jme) {
  const double jme2 = jme * jme;
  const double jme3 = jme2 * jme;
  return WrapDegrees(280.4664567 + 360007.6982779 * jme + 0.03032028 * jme2 + jme3 / 49931.0 - jme2 * jme2 / 15300.0 -
                     jme3 * jme2 / 2000000.0);
}

void Require(bool ok, const std::string& name, const std::string& problem) {
  if (!ok) throw InputError("", name, problem);
}

std::string Number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

void RequireInRange(double value, double lo, double hi, const std::string& name, const char* unit) {
  Require(std::isfinite(value) && value >= lo && value <= hi, name,
          "must be a finite number in [" + Number(lo) + ", " + Number(hi) + "] " + unit + ", got " + Number(value));
}

}  // namespace

void ValidateSunObserver(const SunObserver& observer, const SunObserverNames& names) {
  RequireInRange(observer.latitude_deg, -90, 90, names.latitude, "degrees");
  RequireInRange(observer.longitude_deg, -180, 180, names.longitude, "degrees");
  // SPA's own lower limit; an upper one only to keep non-finite and absurd values out (geostationary orbit).
  RequireInRange(observer.elevation_m, -6500000, 36000000, names.elevation, "m");
  RequireInRange(observer.pressure_hpa, 0, 5000, names.pressure, "hPa");
  RequireInRange(observer.temperature_c, -100, 100, names.temperature, "degrees C");
}

void ValidateSunObserver(const SunObserver& observer, std::string_view path_prefix) {
  const std::string p(path_prefix);
  ValidateSunObserver(observer, SunObserverNames{p + "latitude_deg", p + "longitude_deg", p + "elevation_m",
                                                 p + "pressure_hpa", p + "temperature_c"});
}

double DeltaTSeconds(double y) {
  // Espenak & Meeus (2006) piecewise polynomials; y is the fractional year.
  if (!std::isfinite(y)) return y;
  auto parabola = [](double year) {
    const double u = (year - 1820.0) / 100.0;
    return -20.0 + 32.0 * u * u;
  };
  if (y < -500) return parabola(y);
  if (y < 500) {
    const double u = y / 100.0;
    return 10583.6 +
           u * (-1014.41 + u * (33.78311 + u * (-5.952053 + u * (-0.1798452 + u * (0.022174192 + u * 0.0090316521)))));
  }
  if (y < 1600) {
    const double u = (y - 1000.0) / 100.0;
    return 1574.2 +
           u * (-556.01 + u * (71.23472 + u * (0.319781 + u * (-0.8503463 + u * (-0.005050998 + u * 0.0083572073)))));
  }
  if (y < 1700) {
    const double t = y - 1600.0;
    return 120.0 + t * (-0.9808 + t * (-0.01532 + t / 7129.0));
  }
  if (y < 1800) {
    const double t = y - 1700.0;
    return 8.83 + t * (0.1603 + t * (-0.0059285 + t * (0.00013336 - t / 1174000.0)));
  }
  if (y < 1860) {
    const double t = y - 1800.0;
    return 13.72 +
           t * (-0.332447 +
                t * (0.0068612 + t * (0.0041116 + t * (-0.00037436 + t * (0.0000121272 +
                                                                          t * (-0.0000001699 + t * 0.000000000875))))));
  }
  if (y < 1900) {
    const double t = y - 1860.0;
    return 7.62 + t * (0.5737 + t * (-0.251754 + t * (0.01680668 + t * (-0.0004473624 + t / 233174.0))));
  }
  if (y < 1920) {
    const double t = y - 1900.0;
    return -2.79 + t * (1.494119 + t * (-0.0598939 + t * (0.0061966 - t * 0.000197)));
  }
  if (y < 1941) {
    const double t = y - 1920.0;
    return 21.20 + t * (0.84493 + t * (-0.076100 + t * 0.0020936));
  }
  if (y < 1961) {
    const double t = y - 1950.0;
    return 29.07 + t * (0.407 + t * (-1.0 / 233.0 + t / 2547.0));
  }
  if (y < 1986) {
    const double t = y - 1975.0;
    return 45.45 + t * (1.067 + t * (-1.0 / 260.0 - t / 718.0));
  }
  if (y < 2005) {
    const double t = y - 2000.0;
    return 63.86 + t * (0.3345 + t * (-0.060374 + t * (0.0017275 + t * (0.000651814 + t * 0.00002373599))));
  }
  if (y < 2050) {
    const double t = y - 2000.0;
    return 62.92 + t * (0.32217 + t * 0.005589);
  }
  if (y < 2150) return parabola(y) - 0.5628 * (2150.0 - y);
  return parabola(y);
}

namespace {

// 3.1, eqs. 4-8: time scales. JD is UT1 (Earth rotation); JDE is TT (ephemeris of the Earth's orbit).
struct SpaTime {
  double jd, jc, jce, jme;
};

SpaTime TimeScales(const UtcTime& t, double deltaT, double deltaUt1_s) {
  const double jd = JulianDayUt(t) + deltaUt1_s / 86400.0;
  const double jde = jd + deltaT / 86400.0;        // (5)
  const double jc = (jd - 2451545.0) / 36525.0;    // (6)
  const double jce = (jde - 2451545.0) / 36525.0;  // (7)
  const double jme = jce / 10.0;                   // (8)
  return {jd, jc, jce, jme};
}

// Checks the inputs of ComputeSunPosition; returns the Delta T to use (TT − UT, seconds).
double CheckedDeltaT(const UtcTime& t, const SunObserver& observer, std::optional<double> deltaT_s, double deltaUt1_s) {
  ValidateSunObserver(observer, SunObserverNames{});
  Require(std::isfinite(t.fraction_s) && t.fraction_s >= 0 && t.fraction_s < 1, "time",
          "fraction of the second must be in [0, 1), got " + Number(t.fraction_s));
  // SPA's stated validity: years -2000..6000 (the Earth series and Delta T degrade beyond).
  const double decimalYear = DecimalYear(t);
  Require(decimalYear >= -2000.0 && decimalYear < 6001.0, "time",
          "year " + Number(std::floor(decimalYear)) + " is outside SPA's validity range -2000..6000");
  const double deltaT = deltaT_s ? *deltaT_s : DeltaTSeconds(decimalYear);
  // Not SPA's +-8000 s: the model itself exceeds it before ~400 and after ~2900 (47000 s at -2000), and the
  // value only shifts the ephemeris time. More than a day is surely a unit mistake.
  RequireInRange(deltaT, -86400, 86400, "delta_t_s", "s");
  Require(std::isfinite(deltaUt1_s) && deltaUt1_s > -1 && deltaUt1_s < 1, "delta_ut1_s",
          "must be in (-1, 1) s, got " + Number(deltaUt1_s));
  return deltaT;
}

// The sun seen from the Earth's centre (3.2-3.10).
struct GeocentricSun {
  double r_au;        // Earth-sun distance
  Nutation nutation;  // 3.4
  double epsilon;     // true obliquity of the ecliptic, radians
  double nu_deg;      // apparent sidereal time at Greenwich
  double alpha_deg;   // right ascension
  double delta;       // declination, radians
};

GeocentricSun ComputeGeocentricSun(const SpaTime& time) {
  const double jme = time.jme, jc = time.jc;
  // 3.2, eqs. 9-12: heliocentric ecliptic coordinates of the Earth (mean equinox of date).
  const double l_deg = WrapDegrees(Deg(detail::EarthLongitudeRad(jme)));
  const double b_deg = Deg(detail::EarthLatitudeRad(jme));
  const double r_au = detail::EarthRadiusAu(jme);

  // 3.3, eqs. 13-14: geocentric coordinates of the sun.
  const double theta_deg = WrapDegrees(l_deg + 180.0);
  const double beta_deg = -b_deg;

  // 3.4-3.7, eqs. 15-27: nutation, true obliquity, aberration, apparent longitude.
  const Nutation nutation = detail::ComputeNutation(time.jce);
  const double epsilon_deg = MeanObliquityArcsec(jme) / 3600.0 + nutation.obliquity_deg;  // (25)
  const double aberration_deg = -20.4898 / (3600.0 * r_au);                               // (26)
  const double lambda_deg = theta_deg + nutation.longitude_deg + aberration_deg;          // (27)

  // 3.8, eqs. 28-29: apparent sidereal time at Greenwich.
  const double nu0_deg =
      WrapDegrees(280.46061837 + 360.98564736629 * (time.jd - 2451545.0) + jc * jc * (0.000387933 - jc / 38710000.0));
  const double epsilon = Rad(epsilon_deg);
  const double nu_deg = nu0_deg + nutation.longitude_deg * std::cos(epsilon);

  // 3.9-3.10, eqs. 30-31: geocentric right ascension and declination.
  const double lambda = Rad(lambda_deg);
  const double beta = Rad(beta_deg);
  const double alpha_deg = WrapDegrees(
      Deg(std::atan2(std::sin(lambda) * std::cos(epsilon) - std::tan(beta) * std::sin(epsilon), std::cos(lambda))));
  const double delta =
      std::asin(std::sin(beta) * std::cos(epsilon) + std::cos(beta) * std::sin(epsilon) * std::sin(lambda));
  return {r_au, nutation, epsilon, nu_deg, alpha_deg, delta};
}

// The sun seen from the observer (3.11-3.15).
struct TopocentricSun {
  double deltaPrime;   // declination, radians
  double hPrime_deg;   // local hour angle
  double e0_deg;       // elevation without refraction
  double e_deg;        // with refraction
  double azimuth_deg;  // from north
};

TopocentricSun ComputeTopocentricSun(const GeocentricSun& g, const SunObserver& observer) {
  const double delta = g.delta;
  // 3.11, eq. 32: observer local hour angle (longitude east positive).
  const double h_deg = WrapDegrees(g.nu_deg + observer.longitude_deg - g.alpha_deg);

  // 3.12-3.13, eqs. 33-40: parallax, moving from the Earth's centre to the observer on the ellipsoid.
  const double xi = Rad(8.794 / (3600.0 * g.r_au));  // equatorial horizontal parallax (33)
  const double phi = Rad(observer.latitude_deg);
  const double u = std::atan(0.99664719 * std::tan(phi));  // reduced latitude, 1 - f = 0.99664719 (34)
  const double x = std::cos(u) + observer.elevation_m / 6378140.0 * std::cos(phi);               // (35)
  const double y = 0.99664719 * std::sin(u) + observer.elevation_m / 6378140.0 * std::sin(phi);  // (36)
  const double h = Rad(h_deg);
  const double parallaxDenominator = std::cos(delta) - x * std::sin(xi) * std::cos(h);
  const double deltaAlpha = std::atan2(-x * std::sin(xi) * std::sin(h), parallaxDenominator);  // (37)
  const double deltaPrime =
      std::atan2((std::sin(delta) - y * std::sin(xi)) * std::cos(deltaAlpha), parallaxDenominator);  // (39)
  const double hPrime_deg = WrapDegrees(h_deg - Deg(deltaAlpha));                                    // (40)
  const double hPrime = Rad(hPrime_deg);

  // 3.14, eqs. 41-44: elevation, then refraction (Bennett's formula with Saemundsson's pressure and
  // temperature scaling), only while the sun's upper limb may be above the refracted horizon.
  const double e0_deg = Deg(std::asin(std::sin(phi) * std::sin(deltaPrime) +
                                      std::cos(phi) * std::cos(deltaPrime) * std::cos(hPrime)));  // (41)
  double refraction_deg = 0;
  if (observer.pressure_hpa > 0 && e0_deg >= -(kSpaSunRadiusDeg + kSpaHorizonRefractionDeg)) {
    refraction_deg = (observer.pressure_hpa / 1010.0) * (283.0 / (273.0 + observer.temperature_c)) * 1.02 /
                     (60.0 * std::tan(Rad(e0_deg + 10.3 / (e0_deg + 5.11))));  // (42)
  }
  const double e_deg = e0_deg + refraction_deg;  // (43)

  // 3.15, eqs. 45-46: azimuth, measured from north (SPA's Gamma is from south, hence + 180).
  const double gamma_deg = Deg(
      std::atan2(std::sin(hPrime), std::cos(hPrime) * std::sin(phi) - std::tan(deltaPrime) * std::cos(phi)));  // (45)
  const double azimuth_deg = WrapDegrees(gamma_deg + 180.0);                                                   // (46)
  return {deltaPrime, hPrime_deg, e0_deg, e_deg, azimuth_deg};
}

// Appendix A.1, eq. A2: equation of time, degrees -> minutes (4 min per degree), wrapped to +-20 min.
double EquationOfTimeMin(double jme, const GeocentricSun& g) {
  double eot_min =
      4.0 * (SunMeanLongitudeDeg(jme) - 0.0057183 - g.alpha_deg + g.nutation.longitude_deg * std::cos(g.epsilon));
  eot_min = std::fmod(eot_min, 1440.0);
  if (eot_min < -20.0) eot_min += 1440.0;
  if (eot_min > 20.0) eot_min -= 1440.0;
  return eot_min;
}

}  // namespace

SunPosition ComputeSunPosition(const UtcTime& t, const SunObserver& observer, std::optional<double> deltaT_s,
                               double deltaUt1_s) {
  const double deltaT = CheckedDeltaT(t, observer, deltaT_s, deltaUt1_s);
  const SpaTime time = TimeScales(t, deltaT, deltaUt1_s);
  const GeocentricSun g = ComputeGeocentricSun(time);
  const TopocentricSun s = ComputeTopocentricSun(g, observer);

  SunPosition out{};
  out.azimuth_deg = s.azimuth_deg;
  out.elevation_deg = s.e_deg;
  out.zenith_deg = 90.0 - s.e_deg;  // (44)
  out.geometricElevation_deg = s.e0_deg;
  out.geometricZenith_deg = 90.0 - s.e0_deg;
  out.equationOfTime_min = EquationOfTimeMin(time.jme, g);
  out.julianDay = time.jd;
  const double a = Rad(s.azimuth_deg);
  const double el = Rad(s.e_deg);
  out.direction = glm::dvec3(std::sin(a) * std::cos(el), std::cos(a) * std::cos(el), std::sin(el));
  out.earthSunDistance_au = g.r_au;
  out.topocentricDeclination_deg = Deg(s.deltaPrime);
  out.topocentricHourAngle_deg = s.hPrime_deg;
  out.deltaT_s = deltaT;
  return out;
}

}  // namespace etalon
