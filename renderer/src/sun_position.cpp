// NREL SPA (Reda & Andreas, NREL/TP-560-34302, rev. 2008). Equation numbers below are the paper's.
#include "etalon/renderer/sun_position.h"

#include <cmath>
#include <cstdio>
#include <span>
#include <string>

#include "etalon/core/error.h"
#include "etalon/core/math.h"

namespace etalon {
namespace {

double Rad(double deg) { return Radians(deg); }
double Deg(double rad) { return Degrees(rad); }

// [0, 360). fmod is exact, and the final guard catches -tiny + 360 rounding up to 360.
double WrapDegrees(double deg) {
  double r = std::fmod(deg, 360.0);
  if (r < 0) r += 360.0;
  return r >= 360.0 ? 0.0 : r;
}

// One term A cos(B + C tau) of the truncated VSOP87 series; A in 1e-8 rad (or 1e-8 AU), B in rad,
// C in rad per Julian millennium.
struct PeriodicTerm {
  double a, b, c;
};

// clang-format off: one term per line, as printed in the paper.
// Table A4.2: Earth periodic terms. L: heliocentric longitude.
constexpr PeriodicTerm kL0[] = {
    {175347046.0, 0, 0},
    {3341656.0, 4.6692568, 6283.07585},
    {34894.0, 4.6261, 12566.1517},
    {3497.0, 2.7441, 5753.3849},
    {3418.0, 2.8289, 3.5231},
    {3136.0, 3.6277, 77713.7715},
    {2676.0, 4.4181, 7860.4194},
    {2343.0, 6.1352, 3930.2097},
    {1324.0, 0.7425, 11506.7698},
    {1273.0, 2.0371, 529.691},
    {1199.0, 1.1096, 1577.3435},
    {990, 5.233, 5884.927},
    {902, 2.045, 26.298},
    {857, 3.508, 398.149},
    {780, 1.179, 5223.694},
    {753, 2.533, 5507.553},
    {505, 4.583, 18849.228},
    {492, 4.205, 775.523},
    {357, 2.92, 0.067},
    {317, 5.849, 11790.629},
    {284, 1.899, 796.298},
    {271, 0.315, 10977.079},
    {243, 0.345, 5486.778},
    {206, 4.806, 2544.314},
    {205, 1.869, 5573.143},
    {202, 2.458, 6069.777},
    {156, 0.833, 213.299},
    {132, 3.411, 2942.463},
    {126, 1.083, 20.775},
    {115, 0.645, 0.98},
    {103, 0.636, 4694.003},
    {102, 0.976, 15720.839},
    {102, 4.267, 7.114},
    {99, 6.21, 2146.17},
    {98, 0.68, 155.42},
    {86, 5.98, 161000.69},
    {85, 1.3, 6275.96},
    {85, 3.67, 71430.7},
    {80, 1.81, 17260.15},
    {79, 3.04, 12036.46},
    {75, 1.76, 5088.63},
    {74, 3.5, 3154.69},
    {74, 4.68, 801.82},
    {70, 0.83, 9437.76},
    {62, 3.98, 8827.39},
    {61, 1.82, 7084.9},
    {57, 2.78, 6286.6},
    {56, 4.39, 14143.5},
    {56, 3.47, 6279.55},
    {52, 0.19, 12139.55},
    {52, 1.33, 1748.02},
    {51, 0.28, 5856.48},
    {49, 0.49, 1194.45},
    {41, 5.37, 8429.24},
    {41, 2.4, 19651.05},
    {39, 6.17, 10447.39},
    {37, 6.04, 10213.29},
    {37, 2.57, 1059.38},
    {36, 1.71, 2352.87},
    {36, 1.78, 6812.77},
    {33, 0.59, 17789.85},
    {30, 0.44, 83996.85},
    {30, 2.74, 1349.87},
    {25, 3.16, 4690.48},
};
constexpr PeriodicTerm kL1[] = {
    {628331966747.0, 0, 0},
    {206059.0, 2.678235, 6283.07585},
    {4303.0, 2.6351, 12566.1517},
    {425.0, 1.59, 3.523},
    {119.0, 5.796, 26.298},
    {109.0, 2.966, 1577.344},
    {93, 2.59, 18849.23},
    {72, 1.14, 529.69},
    {68, 1.87, 398.15},
    {67, 4.41, 5507.55},
    {59, 2.89, 5223.69},
    {56, 2.17, 155.42},
    {45, 0.4, 796.3},
    {36, 0.47, 775.52},
    {29, 2.65, 7.11},
    {21, 5.34, 0.98},
    {19, 1.85, 5486.78},
    {19, 4.97, 213.3},
    {17, 2.99, 6275.96},
    {16, 0.03, 2544.31},
    {16, 1.43, 2146.17},
    {15, 1.21, 10977.08},
    {12, 2.83, 1748.02},
    {12, 3.26, 5088.63},
    {12, 5.27, 1194.45},
    {12, 2.08, 4694},
    {11, 0.77, 553.57},
    {10, 1.3, 6286.6},
    {10, 4.24, 1349.87},
    {9, 2.7, 242.73},
    {9, 5.64, 951.72},
    {8, 5.3, 2352.87},
    {6, 2.65, 9437.76},
    {6, 4.67, 4690.48},
};
constexpr PeriodicTerm kL2[] = {
    {52919.0, 0, 0},    {8720.0, 1.0721, 6283.0758}, {309.0, 0.867, 12566.152}, {27, 0.05, 3.52},   {16, 5.19, 26.3},
    {16, 3.68, 155.42}, {10, 0.76, 18849.23},        {9, 2.06, 77713.77},       {7, 0.83, 775.52},  {5, 4.66, 1577.34},
    {4, 1.03, 7.11},    {4, 3.44, 5573.14},          {3, 5.14, 796.3},          {3, 6.05, 5507.55}, {3, 1.19, 242.73},
    {3, 6.12, 529.69},  {3, 0.31, 398.15},           {3, 2.28, 553.57},         {2, 4.38, 5223.69}, {2, 3.75, 0.98},
};
constexpr PeriodicTerm kL3[] = {
    {289.0, 5.844, 6283.076}, {35, 0, 0},         {17, 5.49, 12566.15}, {3, 5.2, 155.42},
    {1, 4.72, 3.52},          {1, 5.3, 18849.23}, {1, 5.97, 242.73},
};
constexpr PeriodicTerm kL4[] = {{114.0, 3.142, 0}, {8, 4.13, 6283.08}, {1, 3.84, 12566.15}};
constexpr PeriodicTerm kL5[] = {{1, 3.14, 0}};

// B: heliocentric latitude.
constexpr PeriodicTerm kB0[] = {
    {280.0, 3.199, 84334.662}, {102.0, 5.422, 5507.553}, {80, 3.88, 5223.69}, {44, 3.7, 2352.87}, {32, 4, 1577.34},
};
constexpr PeriodicTerm kB1[] = {{9, 3.9, 5507.55}, {6, 1.73, 5223.69}};

// R: radius vector (AU).
constexpr PeriodicTerm kR0[] = {
    {100013989.0, 0, 0},
    {1670700.0, 3.0984635, 6283.07585},
    {13956.0, 3.05525, 12566.1517},
    {3084.0, 5.1985, 77713.7715},
    {1628.0, 1.1739, 5753.3849},
    {1576.0, 2.8469, 7860.4194},
    {925.0, 5.453, 11506.77},
    {542.0, 4.564, 3930.21},
    {472.0, 3.661, 5884.927},
    {346.0, 0.964, 5507.553},
    {329.0, 5.9, 5223.694},
    {307.0, 0.299, 5573.143},
    {243.0, 4.273, 11790.629},
    {212.0, 5.847, 1577.344},
    {186.0, 5.022, 10977.079},
    {175.0, 3.012, 18849.228},
    {110.0, 5.055, 5486.778},
    {98, 0.89, 6069.78},
    {86, 5.69, 15720.84},
    {86, 1.27, 161000.69},
    {65, 0.27, 17260.15},
    {63, 0.92, 529.69},
    {57, 2.01, 83996.85},
    {56, 5.24, 71430.7},
    {49, 3.25, 2544.31},
    {47, 2.58, 775.52},
    {45, 5.54, 9437.76},
    {43, 6.01, 6275.96},
    {39, 5.36, 4694},
    {38, 2.39, 8827.39},
    {37, 0.83, 19651.05},
    {37, 4.9, 12139.55},
    {36, 1.67, 12036.46},
    {35, 1.84, 2942.46},
    {33, 0.24, 7084.9},
    {32, 0.18, 5088.63},
    {32, 1.78, 398.15},
    {28, 1.21, 6286.6},
    {28, 1.9, 6279.55},
    {26, 4.59, 10447.39},
};
constexpr PeriodicTerm kR1[] = {
    {103019.0, 1.10749, 6283.07585},
    {1721.0, 1.0644, 12566.1517},
    {702.0, 3.142, 0},
    {32, 1.02, 18849.23},
    {31, 2.84, 5507.55},
    {25, 1.32, 5223.69},
    {18, 1.42, 1577.34},
    {10, 5.91, 10977.08},
    {9, 1.42, 6275.96},
    {9, 0.27, 5486.78},
};
constexpr PeriodicTerm kR2[] = {
    {4359.0, 5.7846, 6283.0758}, {124.0, 5.579, 12566.152}, {12, 3.14, 0},
    {9, 3.63, 77713.77},         {6, 1.87, 5573.14},        {3, 5.47, 18849.23},
};
constexpr PeriodicTerm kR3[] = {{145.0, 4.273, 6283.076}, {7, 3.92, 12566.15}};
constexpr PeriodicTerm kR4[] = {{4, 2.56, 6283.08}};

// clang-format on

static_assert(std::size(kL0) == 64 && std::size(kL1) == 34 && std::size(kL2) == 20 && std::size(kL3) == 7 &&
              std::size(kL4) == 3 && std::size(kL5) == 1);
static_assert(std::size(kB0) == 5 && std::size(kB1) == 2);
static_assert(std::size(kR0) == 40 && std::size(kR1) == 10 && std::size(kR2) == 6 && std::size(kR3) == 2 &&
              std::size(kR4) == 1);

using Series = std::span<const PeriodicTerm>;
constexpr Series kLSeries[] = {kL0, kL1, kL2, kL3, kL4, kL5};
constexpr Series kBSeries[] = {kB0, kB1};
constexpr Series kRSeries[] = {kR0, kR1, kR2, kR3, kR4};

// Eqs. 9-11: X_i = sum_j A_j cos(B_j + C_j JME); X = (X_0 + X_1 JME + X_2 JME^2 + ...) / 1e8.
double EvaluateEarthSeries(std::span<const Series> series, double jme) {
  double total = 0;
  double jme_power = 1;
  for (const Series terms : series) {
    double sum = 0;
    for (const PeriodicTerm& t : terms) sum += t.a * std::cos(t.b + t.c * jme);
    total += sum * jme_power;
    jme_power *= jme;
  }
  return total / 1e8;
}

// Table A4.3: periodic terms for the nutation in longitude and obliquity (IAU 1980 series, the 63 largest
// terms). Multiples of D, M, M', F, Omega (eqs. 15-19); Delta psi = (a + b JCE) sin(arg),
// Delta epsilon = (c + d JCE) cos(arg), in 0.0001 arcsec (eqs. 20-21).
struct NutationTerm {
  int y[5];
  double a, b, c, d;
};
// clang-format off
constexpr NutationTerm kNutation[] = {
    {{0, 0, 0, 0, 1}, -171996, -174.2, 92025, 8.9},
    {{-2, 0, 0, 2, 2}, -13187, -1.6, 5736, -3.1},
    {{0, 0, 0, 2, 2}, -2274, -0.2, 977, -0.5},
    {{0, 0, 0, 0, 2}, 2062, 0.2, -895, 0.5},
    {{0, 1, 0, 0, 0}, 1426, -3.4, 54, -0.1},
    {{0, 0, 1, 0, 0}, 712, 0.1, -7, 0},
    {{-2, 1, 0, 2, 2}, -517, 1.2, 224, -0.6},
    {{0, 0, 0, 2, 1}, -386, -0.4, 200, 0},
    {{0, 0, 1, 2, 2}, -301, 0, 129, -0.1},
    {{-2, -1, 0, 2, 2}, 217, -0.5, -95, 0.3},
    {{-2, 0, 1, 0, 0}, -158, 0, 0, 0},
    {{-2, 0, 0, 2, 1}, 129, 0.1, -70, 0},
    {{0, 0, -1, 2, 2}, 123, 0, -53, 0},
    {{2, 0, 0, 0, 0}, 63, 0, 0, 0},
    {{0, 0, 1, 0, 1}, 63, 0.1, -33, 0},
    {{2, 0, -1, 2, 2}, -59, 0, 26, 0},
    {{0, 0, -1, 0, 1}, -58, -0.1, 32, 0},
    {{0, 0, 1, 2, 1}, -51, 0, 27, 0},
    {{-2, 0, 2, 0, 0}, 48, 0, 0, 0},
    {{0, 0, -2, 2, 1}, 46, 0, -24, 0},
    {{2, 0, 0, 2, 2}, -38, 0, 16, 0},
    {{0, 0, 2, 2, 2}, -31, 0, 13, 0},
    {{0, 0, 2, 0, 0}, 29, 0, 0, 0},
    {{-2, 0, 1, 2, 2}, 29, 0, -12, 0},
    {{0, 0, 0, 2, 0}, 26, 0, 0, 0},
    {{-2, 0, 0, 2, 0}, -22, 0, 0, 0},
    {{0, 0, -1, 2, 1}, 21, 0, -10, 0},
    {{0, 2, 0, 0, 0}, 17, -0.1, 0, 0},
    {{2, 0, -1, 0, 1}, 16, 0, -8, 0},
    {{-2, 2, 0, 2, 2}, -16, 0.1, 7, 0},
    {{0, 1, 0, 0, 1}, -15, 0, 9, 0},
    {{-2, 0, 1, 0, 1}, -13, 0, 7, 0},
    {{0, -1, 0, 0, 1}, -12, 0, 6, 0},
    {{0, 0, 2, -2, 0}, 11, 0, 0, 0},
    {{2, 0, -1, 2, 1}, -10, 0, 5, 0},
    {{2, 0, 1, 2, 2}, -8, 0, 3, 0},
    {{0, 1, 0, 2, 2}, 7, 0, -3, 0},
    {{-2, 1, 1, 0, 0}, -7, 0, 0, 0},
    {{0, -1, 0, 2, 2}, -7, 0, 3, 0},
    {{2, 0, 0, 2, 1}, -7, 0, 3, 0},
    {{2, 0, 1, 0, 0}, 6, 0, 0, 0},
    {{-2, 0, 2, 2, 2}, 6, 0, -3, 0},
    {{-2, 0, 1, 2, 1}, 6, 0, -3, 0},
    {{2, 0, -2, 0, 1}, -6, 0, 3, 0},
    {{2, 0, 0, 0, 1}, -6, 0, 3, 0},
    {{0, -1, 1, 0, 0}, 5, 0, 0, 0},
    {{-2, -1, 0, 2, 1}, -5, 0, 3, 0},
    {{-2, 0, 0, 0, 1}, -5, 0, 3, 0},
    {{0, 0, 2, 2, 1}, -5, 0, 3, 0},
    {{-2, 0, 2, 0, 1}, 4, 0, 0, 0},
    {{-2, 1, 0, 2, 1}, 4, 0, 0, 0},
    {{0, 0, 1, -2, 0}, 4, 0, 0, 0},
    {{-1, 0, 1, 0, 0}, -4, 0, 0, 0},
    {{-2, 1, 0, 0, 0}, -4, 0, 0, 0},
    {{1, 0, 0, 0, 0}, -4, 0, 0, 0},
    {{0, 0, 1, 2, 0}, 3, 0, 0, 0},
    {{0, 0, -2, 2, 2}, -3, 0, 0, 0},
    {{-1, -1, 1, 0, 0}, -3, 0, 0, 0},
    {{0, 1, 1, 0, 0}, -3, 0, 0, 0},
    {{0, -1, 1, 2, 2}, -3, 0, 0, 0},
    {{2, -1, -1, 2, 2}, -3, 0, 0, 0},
    {{0, 0, 3, 2, 2}, -3, 0, 0, 0},
    {{2, -1, 0, 2, 2}, -3, 0, 0, 0},
};
// clang-format on
static_assert(std::size(kNutation) == 63);

struct Nutation {
  double longitude_deg;  // Delta psi
  double obliquity_deg;  // Delta epsilon
};

// Eqs. 15-23.
Nutation ComputeNutation(double jce) {
  const double jce2 = jce * jce;
  const double jce3 = jce2 * jce;
  const double x[5] = {
      297.85036 + 445267.111480 * jce - 0.0019142 * jce2 + jce3 / 189474.0,  // D, mean elongation of the moon (15)
      357.52772 + 35999.050340 * jce - 0.0001603 * jce2 - jce3 / 300000.0,   // M, sun's mean anomaly (16)
      134.96298 + 477198.867398 * jce + 0.0086972 * jce2 + jce3 / 56250.0,   // M', moon's mean anomaly (17)
      93.27191 + 483202.017538 * jce - 0.0036825 * jce2 + jce3 / 327270.0,   // F, moon's argument of latitude (18)
      125.04452 - 1934.136261 * jce + 0.0020708 * jce2 + jce3 / 450000.0,    // Omega, moon's ascending node (19)
  };
  double sum_psi = 0;
  double sum_epsilon = 0;
  for (const NutationTerm& term : kNutation) {
    double arg_deg = 0;
    for (int j = 0; j < 5; ++j) arg_deg += x[j] * term.y[j];
    const double arg = Rad(arg_deg);
    sum_psi += (term.a + term.b * jce) * std::sin(arg);
    sum_epsilon += (term.c + term.d * jce) * std::cos(arg);
  }
  return {sum_psi / 36000000.0, sum_epsilon / 36000000.0};  // eqs. 22-23: 0.0001" -> degrees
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

SunPosition ComputeSunPosition(const UtcTime& t, const SunObserver& observer, std::optional<double> delta_t_s,
                               double delta_ut1_s) {
  ValidateSunObserver(observer, SunObserverNames{});
  Require(std::isfinite(t.fraction_s) && t.fraction_s >= 0 && t.fraction_s < 1, "time",
          "fraction of the second must be in [0, 1), got " + Number(t.fraction_s));
  // SPA's stated validity: years -2000..6000 (the Earth series and Delta T degrade beyond).
  const double decimal_year = DecimalYear(t);
  Require(decimal_year >= -2000.0 && decimal_year < 6001.0, "time",
          "year " + Number(std::floor(decimal_year)) + " is outside SPA's validity range -2000..6000");
  const double delta_t = delta_t_s ? *delta_t_s : DeltaTSeconds(decimal_year);
  // Not SPA's +-8000 s: the model itself exceeds it before ~400 and after ~2900 (47000 s at -2000), and the
  // value only shifts the ephemeris time. More than a day is surely a unit mistake.
  RequireInRange(delta_t, -86400, 86400, "delta_t_s", "s");
  Require(std::isfinite(delta_ut1_s) && delta_ut1_s > -1 && delta_ut1_s < 1, "delta_ut1_s",
          "must be in (-1, 1) s, got " + Number(delta_ut1_s));

  // 3.1, eqs. 4-8: time scales. JD is UT1 (Earth rotation); JDE is TT (ephemeris of the Earth's orbit).
  const double jd = JulianDayUt(t) + delta_ut1_s / 86400.0;
  const double jde = jd + delta_t / 86400.0;       // (5)
  const double jc = (jd - 2451545.0) / 36525.0;    // (6)
  const double jce = (jde - 2451545.0) / 36525.0;  // (7)
  const double jme = jce / 10.0;                   // (8)

  // 3.2, eqs. 9-12: heliocentric ecliptic coordinates of the Earth (mean equinox of date).
  const double l_deg = WrapDegrees(Deg(EvaluateEarthSeries(kLSeries, jme)));
  const double b_deg = Deg(EvaluateEarthSeries(kBSeries, jme));
  const double r_au = EvaluateEarthSeries(kRSeries, jme);

  // 3.3, eqs. 13-14: geocentric coordinates of the sun.
  const double theta_deg = WrapDegrees(l_deg + 180.0);
  const double beta_deg = -b_deg;

  // 3.4-3.7, eqs. 15-27: nutation, true obliquity, aberration, apparent longitude.
  const Nutation nutation = ComputeNutation(jce);
  const double epsilon_deg = MeanObliquityArcsec(jme) / 3600.0 + nutation.obliquity_deg;  // (25)
  const double aberration_deg = -20.4898 / (3600.0 * r_au);                               // (26)
  const double lambda_deg = theta_deg + nutation.longitude_deg + aberration_deg;          // (27)

  // 3.8, eqs. 28-29: apparent sidereal time at Greenwich.
  const double nu0_deg =
      WrapDegrees(280.46061837 + 360.98564736629 * (jd - 2451545.0) + jc * jc * (0.000387933 - jc / 38710000.0));
  const double epsilon = Rad(epsilon_deg);
  const double nu_deg = nu0_deg + nutation.longitude_deg * std::cos(epsilon);

  // 3.9-3.10, eqs. 30-31: geocentric right ascension and declination.
  const double lambda = Rad(lambda_deg);
  const double beta = Rad(beta_deg);
  const double alpha_deg = WrapDegrees(
      Deg(std::atan2(std::sin(lambda) * std::cos(epsilon) - std::tan(beta) * std::sin(epsilon), std::cos(lambda))));
  const double delta =
      std::asin(std::sin(beta) * std::cos(epsilon) + std::cos(beta) * std::sin(epsilon) * std::sin(lambda));

  // 3.11, eq. 32: observer local hour angle (longitude east positive).
  const double h_deg = WrapDegrees(nu_deg + observer.longitude_deg - alpha_deg);

  // 3.12-3.13, eqs. 33-40: parallax, moving from the Earth's centre to the observer on the ellipsoid.
  const double xi = Rad(8.794 / (3600.0 * r_au));  // equatorial horizontal parallax (33)
  const double phi = Rad(observer.latitude_deg);
  const double u = std::atan(0.99664719 * std::tan(phi));  // reduced latitude, 1 - f = 0.99664719 (34)
  const double x = std::cos(u) + observer.elevation_m / 6378140.0 * std::cos(phi);               // (35)
  const double y = 0.99664719 * std::sin(u) + observer.elevation_m / 6378140.0 * std::sin(phi);  // (36)
  const double h = Rad(h_deg);
  const double parallax_denominator = std::cos(delta) - x * std::sin(xi) * std::cos(h);
  const double delta_alpha = std::atan2(-x * std::sin(xi) * std::sin(h), parallax_denominator);  // (37)
  const double delta_prime =
      std::atan2((std::sin(delta) - y * std::sin(xi)) * std::cos(delta_alpha), parallax_denominator);  // (39)
  const double h_prime_deg = WrapDegrees(h_deg - Deg(delta_alpha));                                    // (40)
  const double h_prime = Rad(h_prime_deg);

  // 3.14, eqs. 41-44: elevation, then refraction (Bennett's formula with Saemundsson's pressure and
  // temperature scaling), only while the sun's upper limb may be above the refracted horizon.
  const double e0_deg = Deg(std::asin(std::sin(phi) * std::sin(delta_prime) +
                                      std::cos(phi) * std::cos(delta_prime) * std::cos(h_prime)));  // (41)
  double refraction_deg = 0;
  if (observer.pressure_hpa > 0 && e0_deg >= -(kSpaSunRadiusDeg + kSpaHorizonRefractionDeg)) {
    refraction_deg = (observer.pressure_hpa / 1010.0) * (283.0 / (273.0 + observer.temperature_c)) * 1.02 /
                     (60.0 * std::tan(Rad(e0_deg + 10.3 / (e0_deg + 5.11))));  // (42)
  }
  const double e_deg = e0_deg + refraction_deg;  // (43)

  // 3.15, eqs. 45-46: azimuth, measured from north (SPA's Gamma is from south, hence + 180).
  const double gamma_deg = Deg(std::atan2(
      std::sin(h_prime), std::cos(h_prime) * std::sin(phi) - std::tan(delta_prime) * std::cos(phi)));  // (45)
  const double azimuth_deg = WrapDegrees(gamma_deg + 180.0);                                           // (46)

  // Appendix A.1, eq. A2: equation of time, degrees -> minutes (4 min per degree), wrapped to +-20 min.
  double eot_min =
      4.0 * (SunMeanLongitudeDeg(jme) - 0.0057183 - alpha_deg + nutation.longitude_deg * std::cos(epsilon));
  eot_min = std::fmod(eot_min, 1440.0);
  if (eot_min < -20.0) eot_min += 1440.0;
  if (eot_min > 20.0) eot_min -= 1440.0;

  SunPosition out{};
  out.azimuth_deg = azimuth_deg;
  out.elevation_deg = e_deg;
  out.zenith_deg = 90.0 - e_deg;  // (44)
  out.geometric_elevation_deg = e0_deg;
  out.geometric_zenith_deg = 90.0 - e0_deg;
  out.equation_of_time_min = eot_min;
  out.julian_day = jd;
  const double a = Rad(azimuth_deg);
  const double el = Rad(e_deg);
  out.direction = glm::dvec3(std::sin(a) * std::cos(el), std::cos(a) * std::cos(el), std::sin(el));
  out.earth_sun_distance_au = r_au;
  out.topocentric_declination_deg = Deg(delta_prime);
  out.topocentric_hour_angle_deg = h_prime_deg;
  out.delta_t_s = delta_t;
  return out;
}

}  // namespace etalon
