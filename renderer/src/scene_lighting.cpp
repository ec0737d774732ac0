// The lighting a scene or conditions file implies (§1.2, §1.3): the sun, the sky and its distribution,
// point sources, ground-reflected light and haze.
#include <memory>

#include "etalon/renderer/atmosphere.h"
#include "etalon/renderer/stage.h"
#include "etalon/renderer/texture.h"

namespace etalon {

Lighting MakeLighting(const SceneDescription& d) {
  Lighting L;
  const bool sunUp = d.sun && d.sun->elevation_deg > 0.0;
  // The sun's irradiance normal to the beam: 1 in relative units, or (atmosphere.spectral) the Planck
  // colour of a 5770 K blackbody attenuated by exp(−τ(λ) m) per band, with the extraterrestrial G band = 1.
  Rgb sunIrr(1.0);
  if (d.spectral && d.sun)
    sunIrr = PlanckBandWeights(d.sunTemperatureK) * DirectBeamTransmittance(d.tau0, d.sun->elevation_deg);
  // Horizontal sky irradiance, as a fraction of the sun's (G band) normal irradiance. Without a direct sun
  // the scale is arbitrary (exposure normalises it), so the sky alone is given unit irradiance.
  double eSky;
  if (d.diffuseRatio)
    eSky = *d.diffuseRatio;
  else if (sunUp)
    eSky = EstimateDiffuseRatio(d.tau0, d.sun->elevation_deg);
  else
    eSky = 1.0;
  if (!sunUp && d.diffuseRatio && *d.diffuseRatio == 0.0 && d.lights.empty()) eSky = 0.0;
  if (d.spectral && sunUp) eSky *= sunIrr.g;
  if (d.cloudCover > 0.0 && sunUp) {
    const ClearSkyIrradiance clear{sunIrr.g, eSky};
    const ClearSkyIrradiance cloudy = CloudCorrected(clear, d.cloudCover, d.sun->elevation_deg);
    sunIrr *= clear.directNormal > 0.0 ? cloudy.directNormal / clear.directNormal : 0.0;
    eSky = cloudy.diffuseHorizontal;
  }
  if (d.sun) L.sun = SunLight{d.sun->dirToSun, sunIrr};
  Rgb skyColour(1.0);
  if (d.skyTemperatureK)
    skyColour = PlanckBandWeights(*d.skyTemperatureK);
  else if (d.spectral)
    skyColour = PlanckBandWeights(12000.0);
  L.sky.radiance = skyColour * (eSky / kPi);
  if (d.cieSkyType && L.sky.IsOn()) {
    // A sun below the horizon still orients the sky's brightness (twilight); no sun: the zenith.
    const Vec3 toSun = d.sun ? d.sun->dirToSun : Vec3(0, 0, 1);
    L.sky.distribution = std::make_shared<const SkyDistribution>(CieStandardSky(*d.cieSkyType), toSun);
  }
  L.points = d.lights;
  if (d.groundReflection && d.ground) {
    // The ground's unshadowed horizontal irradiance: the beam on the horizontal plus the whole sky.
    Rgb eg = kPi * L.sky.radiance;
    if (sunUp) eg += sunIrr * d.sun->dirToSun.z;
    const Rgb albedo = d.ground->texture ? d.ground->texture->mean : d.ground->material.albedo;  // a texture: its mean
    L.groundRadiance = albedo * eg / kPi;
  }
  if (d.extinctionPerKm) {
    L.haze.beta = *d.extinctionPerKm * (d.lengthUnit_m / 1000.0);
    if (d.airlight)
      L.haze.airlight = *d.airlight;
    else
      L.haze.airlight = L.sky.radiance * (L.sky.distribution ? L.sky.distribution->HorizonScale() : 1.0);
  }
  return L;
}

}  // namespace etalon
