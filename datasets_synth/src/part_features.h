// The small feature that breaks a symmetric part's symmetry: an off-centre hole, a boss or a notch at one of
// the shape's feature sites (part_shape.h).
#pragma once

#include <optional>
#include <string>

#include "part_shape.h"

namespace etalon::parts {

struct Feature {
  Json csg;          // the part with the feature
  std::string what;  // "an off-centre hole 5.2 mm across"
};

// The shape with one feature drawn at one of its sites; nullopt when no site takes one (its sites are too
// small, or too near the centre to move it clearly under a rotation). A feature is not too small to see on a
// part of size_m (its footprint's longer side): a hole or boss at least 7 % of it across, a notch at least
// 4.5 % deep and 5.6 % wide.
std::optional<Feature> DrawFeature(const PartShape& shape, double size_m, Rng& rng);

}  // namespace etalon::parts
