// The atmosphere and the sky (book §1.2, §1.3, §1.7; docs/physics.md): spectral weights of blackbody
// sources, the direct beam's attenuation, a clear-sky model of the diffuse irradiance, the cloud-cover
// correction, and the sky's brightness distribution (uniform, or the CIE standard general skies).
#pragma once

#include "etalon/core/math.h"

namespace etalon {

// The wavelengths that stand for the R, G and B channels (nm).
inline constexpr double kBandWavelengthNm[3] = {610.0, 550.0, 465.0};
// The sun's colour temperature (§1.3).
inline constexpr double kSunTemperatureK = 5770.0;

// Kasten & Young (1989) relative optical air mass for an apparent sun elevation (degrees); it replaces the
// book's cosec h, which diverges at the horizon (m(0°) ≈ 38, m(90°) = 1).
double KastenYoungAirMass(double elevation_deg);

// The book's spectral optical depth (§1.3): τ(λ) = 0.1 (550/λ)⁴ + (τ₀ − 0.1)(550/λ) — a Rayleigh part
// (0.1 at 550 nm) and an aerosol part with Ångström exponent 1 — at the three band wavelengths.
// τ₀ < 0.1 (thinner than a pure Rayleigh atmosphere) keeps the Rayleigh part and no aerosol.
Rgb BookOpticalDepth(double tau0);
// Direct-beam transmittance per band: exp(−τ(λ) m), m the Kasten–Young air mass; 0 below the horizon.
Rgb DirectBeamTransmittance(double tau0, double elevation_deg);

// Planck's law (1.2.1) as a spectral radiance relative to its value at Wien's peak λ_max = 2898 µm·K / T
// (1.2.2), so it is 1 at the peak.
double PlanckRelative(double lambda_nm, double temperature_k);
// A blackbody's colour as RGB weights: the relative Planck radiance at the band wavelengths, normalised
// so the G band is 1.
Rgb PlanckBandWeights(double temperature_k);

// Bird & Hulstrom (1981) broadband clear-sky model, as fractions of the extraterrestrial irradiance.
struct ClearSkyOptions {
  double pressure_hpa = 1013.25;
  double ozone_cm = 0.3;
  double water_cm = 1.5;         // precipitable water
  double groundAlbedo = 0.2;     // multiple ground–sky reflection
  double forwardScatter = 0.84;  // B_a, aerosol forward-scattering ratio
};
struct ClearSkyIrradiance {
  double directNormal = 0;       // beam irradiance on a surface facing the sun
  double diffuseHorizontal = 0;  // sky irradiance on a horizontal surface (incl. ground–sky reflections)
};
// The aerosol optical depths the model needs at 380 and 500 nm come from the book's τ(λ): (τ₀ − 0.1)·550/λ.
ClearSkyIrradiance BirdHulstrom(double elevation_deg, double tau0, const ClearSkyOptions& o = {});

// sky.diffuse_ratio when it is absent from a file: Bird & Hulstrom's diffuse horizontal over direct normal
// irradiance; 0 when the sun is below the horizon.
double EstimateDiffuseRatio(double tau0, double sunElevation_deg);

// Cloud-cover correction (Kasten & Czeplak 1980), cover N in [0, 1] (oktas / 8): global horizontal
// G = G_clear (1 − 0.75 N^3.4), diffuse fraction D/G = 0.3 + 0.7 N². Returns the corrected direct-normal
// and diffuse-horizontal irradiances from the clear-sky ones (same units). N = 0 returns them unchanged.
ClearSkyIrradiance CloudCorrected(const ClearSkyIrradiance& clear, double cover, double sunElevation_deg);

// The CIE standard general sky (ISO 15469:2004 / CIE S 011): L(Z, χ)/L_z = f(χ) φ(Z) / (f(Z_s) φ(0)) with
// the gradation φ(Z) = 1 + a exp(b / cos Z) (φ = 1 at the horizon) and the indicatrix
// f(χ) = 1 + c (exp(d χ) − exp(d π/2)) + e cos² χ, χ the angle between the sky element and the sun.
struct CieSkyParams {
  double a = 0, b = -1, c = 0, d = -1, e = 0;
};
// Types 1 … 15 of the standard's table (1: overcast, steep gradation; 5: uniform; 12: CIE clear sky).
CieSkyParams CieStandardSky(int type);
// Relative luminance (arbitrary scale, the same for all directions) towards `dir` (unit, z ≥ 0).
double CieRelativeLuminance(const CieSkyParams& p, const Vec3& dir, const Vec3& toSun);

// A non-uniform sky for one sun direction: the radiance scale towards a direction and the irradiance of a
// tilted plane, both relative to a uniform sky of the same horizontal irradiance. The tilt factor
// E(n)/E_h = ∫ L(ω) max(0, n·ω) dω / ∫ L(ω) ω_z dω over the upper hemisphere is tabulated over the
// normal's zenith (5° steps) and azimuth (5° steps) and interpolated bilinearly; objects do not occlude
// the sky (the same unoccluded approximation as the book's (1 + cos γ)/2).
class SkyDistribution {
 public:
  SkyDistribution(const CieSkyParams& p, const Vec3& toSun);

  // L(dir) / (E_h / π): 1 everywhere for a uniform sky. Directions below the horizon use the horizon.
  double RadianceScale(const Vec3& dir) const;
  // E(n) / E_h for a unit normal n (uniform sky: (1 + n_z)/2).
  double TiltFactor(const Vec3& n) const;
  // The mean of RadianceScale around the horizon (the airlight of distant haze, §1.7).
  double HorizonScale() const { return horizon_; }

  // The tilt factor by brute-force midpoint quadrature over nTheta × 4nTheta sky cells (tests, the table).
  static double TiltFactorBruteForce(const CieSkyParams& p, const Vec3& toSun, const Vec3& n, int nTheta);

 private:
  static constexpr int kZen = 37, kAz = 72;  // table nodes: zenith 0…180°, azimuth 0…355°
  CieSkyParams p_;
  Vec3 toSun_;
  double invMean_ = 1;  // π / ∫ L_rel ω_z dω
  double horizon_ = 1;
  double table_[kZen][kAz] = {};
};

}  // namespace etalon
