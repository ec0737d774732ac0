// The scene-level stress tests' common setup: one sun and sky, and models built from primitives.
#pragma once

#include <vector>

#include "etalon/renderer/csg.h"
#include "etalon/renderer/material.h"
#include "etalon/renderer/primitive.h"
#include "etalon/renderer/scene.h"

namespace etalon::stress {

inline constexpr double kSunAzimuth = 135, kSunElevation = 40;
inline constexpr double kSkyRatio = 0.2;  // horizontal sky irradiance / normal sun irradiance

// The unit vector towards a sun at azimuth azDeg (clockwise from +y, north) and elevation elDeg.
Vec3 SunDirection(double azDeg, double elDeg);

// A model made of the given primitives (model frame), combined by one n-ary operation.
Model MakeModel(std::vector<Primitive> prims, CsgOp op = CsgOp::kUnion, const Material& mat = Material{});

// Sets m.bounds from its CSG tree (after its primitives were built or transformed).
void FinalizeBounds(Model& m);

}  // namespace etalon::stress
