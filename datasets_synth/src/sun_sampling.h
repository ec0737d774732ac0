// A sun given as place + time (private to datasets_synth): a random place and date whose SPA sun passes
// through a wanted elevation, and the local time (with its UTC offset) when it does.
#pragma once

#include <string>

#include "etalon/datasets_synth/photo_chain.h"

namespace etalon {

struct PlaceTimeSun {
  double latitude_deg = 0, longitude_deg = 0;
  std::string time;                           // ISO 8601, local civil time with the zone offset round(longitude / 15) h
  double elevation_deg = 0, azimuth_deg = 0;  // SPA, standard atmosphere (what a scene file's sun resolves to)
};

// Latitude uniform in [-60, 60], longitude in [-180, 180), a date in 2000..2035; the day's elevation curve is
// sampled every 30 min, one crossing of `elevation_deg` is chosen at random (morning or afternoon) and
// bisected to the second. Places/dates whose sun never reaches the elevation are redrawn.
PlaceTimeSun DrawPlaceTimeSun(double elevation_deg, Rng& rng);

// Proleptic Gregorian date of a day count from 1970-01-01 (the inverse of DaysFromCivil).
void CivilFromDays(std::int64_t days, int& year, int& month, int& day);

}  // namespace etalon
