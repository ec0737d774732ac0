// Small planar-geometry helpers: convex hulls and polygons in the plane (the screen-space and shadow
// shells of §5.3, the framing checks of the synthetic photos).
#pragma once

#include <vector>

#include "etalon/core/math.h"

namespace etalon {

// Convex hull, counter-clockwise in a y-up frame (Andrew's monotone chain), without repeated or collinear
// points; fewer than three distinct points are returned as they are (sorted, deduplicated).
std::vector<Vec2> ConvexHull(std::vector<Vec2> points);

// True when p is inside or on the counter-clockwise convex polygon `hull` (grown by `pad`).
bool InsideConvex(const std::vector<Vec2>& hull, const Vec2& p, double pad);

// The separating-axis gap of two convex polygons (counter-clockwise, ≥ 3 vertices): the largest distance
// between their projections onto the unit normal of any edge of either. > 0: they are disjoint, at least
// that far apart (their distance may be larger: it can be reached between two vertices); ≤ 0: they overlap or
// touch, and its magnitude is the least depth of overlap along those normals.
double ConvexSeparation(const std::vector<Vec2>& a, const std::vector<Vec2>& b);

// Absolute area of a simple polygon (shoelace).
double PolygonArea(const std::vector<Vec2>& poly);

// A convex polygon clipped to the rectangle [x0, x1] × [y0, y1] (Sutherland–Hodgman).
std::vector<Vec2> ClipToRect(const std::vector<Vec2>& poly, double x0, double y0, double x1, double y1);

}  // namespace etalon
