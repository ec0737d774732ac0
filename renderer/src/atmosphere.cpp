#include "etalon/renderer/atmosphere.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "etalon/core/error.h"

namespace etalon {

double KastenYoungAirMass(double elevation_deg) {
  const double h = std::fmax(elevation_deg, 0.0);
  return 1.0 / (std::sin(Radians(h)) + 0.50572 * std::pow(h + 6.07995, -1.6364));
}

Rgb BookOpticalDepth(double tau0) {
  Rgb t;
  const double aerosol = std::fmax(tau0 - 0.1, 0.0);
  for (int c = 0; c < 3; ++c) {
    const double x = 550.0 / kBandWavelengthNm[c];
    t[c] = 0.1 * x * x * x * x + aerosol * x;
  }
  return t;
}

Rgb DirectBeamTransmittance(double tau0, double elevation_deg) {
  if (!(elevation_deg > 0.0)) return Rgb(0.0);
  const double m = KastenYoungAirMass(elevation_deg);
  const Rgb tau = BookOpticalDepth(tau0);
  return Rgb(std::exp(-tau.r * m), std::exp(-tau.g * m), std::exp(-tau.b * m));
}

double PlanckRelative(double lambda_nm, double temperature_k) {
  constexpr double kC2 = 1.438777e7;    // second radiation constant h c / k, nm·K
  constexpr double kWien = 2.897772e6;  // Wien's displacement constant, nm·K
  const double lmax = kWien / temperature_k;
  const double x = kC2 / (lambda_nm * temperature_k), xmax = kC2 / (lmax * temperature_k);
  const double r = lmax / lambda_nm;
  return r * r * r * r * r * std::expm1(xmax) / std::expm1(x);
}

Rgb PlanckBandWeights(double temperature_k) {
  ETALON_CHECK(temperature_k > 0 && std::isfinite(temperature_k), "colour temperature must be > 0");
  const double g = PlanckRelative(kBandWavelengthNm[1], temperature_k);
  return Rgb(PlanckRelative(kBandWavelengthNm[0], temperature_k) / g, 1.0,
             PlanckRelative(kBandWavelengthNm[2], temperature_k) / g);
}

ClearSkyIrradiance BirdHulstrom(double elevation_deg, double tau0, const ClearSkyOptions& o) {
  ClearSkyIrradiance out;
  if (!(elevation_deg > 0.0)) return out;
  const double cosZ = std::sin(Radians(elevation_deg));
  const double M = KastenYoungAirMass(elevation_deg);
  const double Mp = M * o.pressure_hpa / 1013.25;  // pressure-corrected air mass
  // Transmittances (Bird & Hulstrom 1981, SERI/TR-642-761): Rayleigh, ozone, mixed gases, water vapour, aerosol.
  const double TR = std::exp(-0.0903 * std::pow(Mp, 0.84) * (1.0 + Mp - std::pow(Mp, 1.01)));
  const double XO = o.ozone_cm * M;
  const double TO =
      1.0 - 0.1611 * XO * std::pow(1.0 + 139.48 * XO, -0.3035) - 0.002715 * XO / (1.0 + 0.044 * XO + 0.0003 * XO * XO);
  const double TUM = std::exp(-0.0127 * std::pow(Mp, 0.26));
  const double XW = o.water_cm * M;
  const double TW = 1.0 - 2.4959 * XW / (std::pow(1.0 + 79.034 * XW, 0.6828) + 6.385 * XW);
  const double aerosol = std::fmax(tau0 - 0.1, 0.0);
  const double tauA380 = aerosol * 550.0 / 380.0, tauA500 = aerosol * 550.0 / 500.0;
  const double tauA = 0.2758 * tauA380 + 0.35 * tauA500;  // broadband aerosol optical depth
  const double TA =
      tauA > 0.0 ? std::exp(-std::pow(tauA, 0.873) * (1.0 + tauA - std::pow(tauA, 0.7088)) * std::pow(M, 0.9108)) : 1.0;
  const double TAA = 1.0 - 0.1 * (1.0 - M + std::pow(M, 1.06)) * (1.0 - TA);  // aerosol absorption
  const double TAS = TA / TAA;                                                // aerosol scattering
  const double direct = 0.9662 * TR * TO * TUM * TW * TA;
  const double scattered = 0.79 * cosZ * TO * TUM * TW * TAA * (0.5 * (1.0 - TR) + o.forwardScatter * (1.0 - TAS)) /
                           (1.0 - M + std::pow(M, 1.02));
  const double skyAlbedo = 0.0685 + (1.0 - o.forwardScatter) * (1.0 - TAS);
  const double global = (direct * cosZ + scattered) / (1.0 - o.groundAlbedo * skyAlbedo);
  out.directNormal = std::fmax(direct, 0.0);
  out.diffuseHorizontal = std::fmax(global - direct * cosZ, 0.0);
  return out;
}

double EstimateDiffuseRatio(double tau0, double sunElevation_deg) {
  if (!(sunElevation_deg > 0.0)) return 0.0;
  const ClearSkyIrradiance c = BirdHulstrom(sunElevation_deg, tau0);
  return c.diffuseHorizontal / std::fmax(c.directNormal, 1e-9);
}

ClearSkyIrradiance CloudCorrected(const ClearSkyIrradiance& clear, double cover, double sunElevation_deg) {
  if (!(cover > 0.0)) return clear;
  const double N = std::fmin(cover, 1.0);
  const double sinh = std::fmax(std::sin(Radians(sunElevation_deg)), 0.0);
  const double gClear = clear.directNormal * sinh + clear.diffuseHorizontal;
  const double g = gClear * (1.0 - 0.75 * std::pow(N, 3.4));
  ClearSkyIrradiance out;
  out.diffuseHorizontal = g * std::fmin(0.3 + 0.7 * N * N, 1.0);
  // The diffuse fraction of a clear sky may exceed 0.3 (low sun, turbid air): never add diffuse light.
  out.diffuseHorizontal = std::fmax(out.diffuseHorizontal, std::fmin(clear.diffuseHorizontal, g));
  const double beamH = std::fmax(g - out.diffuseHorizontal, 0.0);
  out.directNormal = sinh > 0.0 ? std::fmin(beamH / sinh, clear.directNormal) : 0.0;
  return out;
}

CieSkyParams CieStandardSky(int type) {
  // ISO 15469:2004 / CIE S 011/E:2003, table 1 (a, b: gradation group; c, d, e: indicatrix group).
  static const CieSkyParams kTable[15] = {
      {4.0, -0.70, 0, -1.0, 0.00},   {4.0, -0.70, 2, -1.5, 0.15},   {1.1, -0.80, 0, -1.0, 0.00},
      {1.1, -0.80, 2, -1.5, 0.15},   {0.0, -1.00, 0, -1.0, 0.00},   {0.0, -1.00, 2, -1.5, 0.15},
      {0.0, -1.00, 5, -2.5, 0.30},   {0.0, -1.00, 10, -3.0, 0.45},  {-1.0, -0.55, 2, -1.5, 0.15},
      {-1.0, -0.55, 5, -2.5, 0.30},  {-1.0, -0.55, 10, -3.0, 0.45}, {-1.0, -0.32, 10, -3.0, 0.45},
      {-1.0, -0.32, 16, -3.0, 0.30}, {-1.0, -0.15, 16, -3.0, 0.30}, {-1.0, -0.15, 24, -2.8, 0.15}};
  ETALON_CHECK(type >= 1 && type <= 15, "CIE standard sky type must be 1 … 15");
  return kTable[type - 1];
}

double CieRelativeLuminance(const CieSkyParams& p, const Vec3& dir, const Vec3& toSun) {
  const double cz = std::fmax(dir.z, 0.0);
  // φ(Z) = 1 + a exp(b / cos Z); at the horizon exp(b / 0) → 0 (b < 0), φ = 1.
  const double grad = cz > 1e-12 ? 1.0 + p.a * std::exp(p.b / cz) : 1.0;
  const double cchi = std::clamp(glm::dot(dir, toSun), -1.0, 1.0);
  const double chi = std::acos(cchi);
  const double ind = 1.0 + p.c * (std::exp(p.d * chi) - std::exp(p.d * kPi / 2)) + p.e * cchi * cchi;
  return std::fmax(grad * ind, 0.0);
}

namespace {

// Midpoint cells of the upper hemisphere: direction, and L_rel dω.
template <class F>
void ForSkyCells(const CieSkyParams& p, const Vec3& toSun, int nTheta, F&& f) {
  const int nPhi = 4 * nTheta;
  const double dt = 0.5 * kPi / nTheta, dp = 2.0 * kPi / nPhi;
  for (int i = 0; i < nTheta; ++i) {
    const double t = (i + 0.5) * dt;
    const double st = std::sin(t), ct = std::cos(t);
    // The exact solid angle of the ring's cells (cos t0 − cos t1) dφ.
    const double dOmega = (std::cos(i * dt) - std::cos((i + 1) * dt)) * dp;
    for (int k = 0; k < nPhi; ++k) {
      const double ph = (k + 0.5) * dp;
      const Vec3 w(st * std::sin(ph), st * std::cos(ph), ct);
      f(w, CieRelativeLuminance(p, w, toSun) * dOmega);
    }
  }
}

Vec3 NormalAt(int iz, int ia) {
  const double t = Radians(5.0 * iz), ph = Radians(5.0 * ia);
  return Vec3(std::sin(t) * std::sin(ph), std::sin(t) * std::cos(ph), std::cos(t));
}

}  // namespace

double SkyDistribution::TiltFactorBruteForce(const CieSkyParams& p, const Vec3& toSun, const Vec3& n, int nTheta) {
  double e = 0.0, eh = 0.0;
  ForSkyCells(p, toSun, nTheta, [&](const Vec3& w, double lw) {
    e += lw * std::fmax(glm::dot(n, w), 0.0);
    eh += lw * w.z;
  });
  return eh > 0.0 ? e / eh : 0.5 * (1.0 + n.z);
}

SkyDistribution::SkyDistribution(const CieSkyParams& p, const Vec3& toSun) : p_(p), toSun_(glm::normalize(toSun)) {
  // One pass of 48 × 192 sky cells (1.875°) against every table normal; structure-of-arrays so the
  // inner product loop vectorises.
  constexpr int kTheta = 48;
  std::vector<double> wx, wy, wz, wl;
  const size_t cells = 4 * kTheta * kTheta;
  for (auto* v : {&wx, &wy, &wz, &wl}) v->reserve(cells);
  double eh = 0.0;
  ForSkyCells(p_, toSun_, kTheta, [&](const Vec3& w, double lw) {
    wx.push_back(w.x);
    wy.push_back(w.y);
    wz.push_back(w.z);
    wl.push_back(lw);
    eh += lw * w.z;
  });
  ETALON_CHECK(eh > 0.0, "the sky distribution has no irradiance");
  invMean_ = kPi / eh;
  const double* px = wx.data();
  const double* py = wy.data();
  const double* pz = wz.data();
  const double* pl = wl.data();
  const size_t nCells = wl.size();
  for (int iz = 0; iz < kZen; ++iz)
    for (int ia = 0; ia < kAz; ++ia) {
      if ((iz == 0 || iz == kZen - 1) && ia > 0) {  // the poles: one normal for every azimuth
        table_[iz][ia] = table_[iz][0];
        continue;
      }
      const Vec3 n = NormalAt(iz, ia);
      double e = 0.0;
      for (size_t k = 0; k < nCells; ++k) e += pl[k] * std::max(0.0, n.x * px[k] + n.y * py[k] + n.z * pz[k]);
      table_[iz][ia] = e / eh;
    }
  double h = 0.0;
  constexpr int kRing = 360;
  for (int k = 0; k < kRing; ++k) {
    const double ph = 2.0 * kPi * (k + 0.5) / kRing;
    h += RadianceScale(Vec3(std::sin(ph), std::cos(ph), 0.0));
  }
  horizon_ = h / kRing;
}

double SkyDistribution::RadianceScale(const Vec3& dir) const {
  Vec3 d = dir;
  if (d.z < 0.0) {
    d.z = 0.0;
    const double l = glm::length(d);
    d = l > 0.0 ? d / l : Vec3(0, 1, 0);
  }
  return CieRelativeLuminance(p_, d, toSun_) * invMean_;
}

double SkyDistribution::TiltFactor(const Vec3& n) const {
  const double zen = Degrees(std::acos(std::clamp(n.z, -1.0, 1.0))) / 5.0;
  double az = Degrees(std::atan2(n.x, n.y)) / 5.0;
  if (az < 0.0) az += kAz;
  const int i0 = std::min(static_cast<int>(zen), kZen - 2);
  const double fz = std::clamp(zen - i0, 0.0, 1.0);
  int a0 = static_cast<int>(az);
  const double fa = az - a0;
  a0 %= kAz;
  const int a1 = (a0 + 1) % kAz;
  const double lo = table_[i0][a0] + fa * (table_[i0][a1] - table_[i0][a0]);
  const double hi = table_[i0 + 1][a0] + fa * (table_[i0 + 1][a1] - table_[i0 + 1][a0]);
  return lo + fz * (hi - lo);
}

}  // namespace etalon
