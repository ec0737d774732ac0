// The periodic-term series of NREL SPA (Reda & Andreas, NREL/TP-560-34302, rev. 2008; equation numbers are
// the paper's): the Earth's heliocentric coordinates (truncated VSOP87, table A4.2) and the nutation
// (IAU 1980, table A4.3). sun_position.cpp runs the algorithm on them.
#pragma once

namespace etalon::detail {

// Eqs. 9-12: the Earth's heliocentric ecliptic coordinates (mean equinox of date) at JME, the Julian
// ephemeris millennium from J2000.0: longitude L and latitude B in radians (not wrapped), radius vector R.
double EarthLongitudeRad(double jme);
double EarthLatitudeRad(double jme);
double EarthRadiusAu(double jme);

struct Nutation {
  double longitude_deg;  // Delta psi
  double obliquity_deg;  // Delta epsilon
};

// Eqs. 15-23, at JCE, the Julian ephemeris century from J2000.0.
Nutation ComputeNutation(double jce);

}  // namespace etalon::detail
