// The azimuths a pass sweeps (§6.2.2: the model is rotated in steps, never the image).
#pragma once

#include <vector>

#include "etalon/recognition/conditions.h"

namespace etalon::search {

// The azimuths of `spec` within one symmetry period: one for a body of revolution (symmetry 0), the
// range's from … to in azimuth steps otherwise (the whole period when the range covers it).
std::vector<double> SweepAzimuths(const SearchSpec& spec, double symmetry_deg);

// The search spec of a coarse pass: its step is coarseStep_deg, but at least the azimuth step and at most
// half the swept range (a restricted range still gets two ends); 0 keeps the azimuth step.
SearchSpec CoarseSpec(const SearchSpec& spec, double symmetry_deg, double coarseStep_deg);

}  // namespace etalon::search
