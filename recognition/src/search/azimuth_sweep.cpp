#include "azimuth_sweep.h"

#include <algorithm>
#include <cmath>

#include "etalon/recognition/recognizer.h"

namespace etalon {

double FoldAzimuth(double a, double sym) {
  if (sym <= 0.0) return 0.0;
  const double p = std::min(360.0, sym);
  double f = std::fmod(a, p);
  if (f < 0) f += p;
  if (f >= p) f = 0;
  return f;
}

double AzimuthError(double a, double b, double sym) {
  if (sym <= 0.0) return 0.0;
  const double p = std::min(360.0, sym);
  double d = std::fmod(std::fabs(a - b), p);
  return std::min(d, p - d);
}

namespace search {

std::vector<double> SweepAzimuths(const SearchSpec& s, double symmetry_deg) {
  std::vector<double> azimuths;
  if (symmetry_deg <= 0.0) {  // a body of revolution: its azimuth is undefined, one reference suffices
    azimuths.push_back(0.0);
    return azimuths;
  }
  const double period = std::min(360.0, symmetry_deg);
  double from = s.azimuthFrom_deg, to = s.azimuthTo_deg;
  if (s.fullCircle || to - from >= period) {
    from = 0;
    to = period - 1e-9;
  }
  if (to - from < 1e-9) {
    azimuths.push_back(from);
    return azimuths;
  }
  const int n = std::max(1, static_cast<int>(std::floor((to - from) / s.azimuthStep_deg + 1e-9)) + 1);
  for (int i = 0; i < n; ++i) azimuths.push_back(from + i * s.azimuthStep_deg);
  return azimuths;
}

SearchSpec CoarseSpec(const SearchSpec& s, double symmetry_deg, double coarseStep_deg) {
  SearchSpec c = s;
  const double period = symmetry_deg > 0 ? std::min(360.0, symmetry_deg) : 360.0;
  const double range = s.fullCircle ? period : std::min(period, s.azimuthTo_deg - s.azimuthFrom_deg);
  c.azimuthStep_deg = std::max(s.azimuthStep_deg, std::min(coarseStep_deg, 0.5 * range));
  return c;
}

}  // namespace search
}  // namespace etalon
