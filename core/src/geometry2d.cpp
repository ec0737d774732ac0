#include "etalon/core/geometry2d.h"

#include <algorithm>
#include <cmath>

namespace etalon {

std::vector<Vec2> ConvexHull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

// True when p is inside or on the counter-clockwise convex polygon `hull` (grown by `pad`).
bool InsideConvex(const std::vector<Vec2>& hull, const Vec2& p, double pad) {
  const size_t n = hull.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = hull[i];
    const Vec2& b = hull[(i + 1) % n];
    const Vec2 e = b - a;
    const double len = glm::length(e);
    if ((e.x * (p.y - a.y) - e.y * (p.x - a.x)) < -pad * len) return false;
  }
  return true;
}

double ConvexSeparation(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  double best = -kInf;
  // The gap along the outward normals of p's edges: q's nearest projection beyond p's farthest one.
  auto alongEdgesOf = [&best](const std::vector<Vec2>& p, const std::vector<Vec2>& q) {
    for (size_t i = 0; i < p.size(); ++i) {
      const Vec2 e = p[(i + 1) % p.size()] - p[i];
      const double len = glm::length(e);
      if (!(len > 0)) continue;
      const Vec2 n(e.y / len, -e.x / len);  // outward for a counter-clockwise polygon
      double pHi = -kInf, qLo = kInf;
      for (const Vec2& v : p) pHi = std::max(pHi, glm::dot(n, v));
      for (const Vec2& v : q) qLo = std::min(qLo, glm::dot(n, v));
      best = std::max(best, qLo - pHi);
    }
  };
  alongEdgesOf(a, b);
  alongEdgesOf(b, a);
  return best;
}

double PolygonArea(const std::vector<Vec2>& poly) {
  double a = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2& p = poly[i];
    const Vec2& q = poly[(i + 1) % poly.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * std::fabs(a);
}

std::vector<Vec2> ClipToRect(const std::vector<Vec2>& poly, double x0, double y0, double x1, double y1) {
  std::vector<Vec2> cur = poly;
  // Each edge of the rectangle as "inside where s·(coordinate) <= s·limit".
  struct Edge {
    int axis;
    double limit;
    double sign;
  };
  const Edge edges[4] = {{0, x0, -1}, {0, x1, 1}, {1, y0, -1}, {1, y1, 1}};
  for (const Edge& e : edges) {
    if (cur.empty()) break;
    std::vector<Vec2> next;
    auto inside = [&](const Vec2& v) { return e.sign * (v[e.axis] - e.limit) <= 0; };
    for (size_t i = 0; i < cur.size(); ++i) {
      const Vec2& a = cur[i];
      const Vec2& b = cur[(i + 1) % cur.size()];
      const bool ia = inside(a), ib = inside(b);
      if (ia) next.push_back(a);
      if (ia != ib) {
        const double t = (e.limit - a[e.axis]) / (b[e.axis] - a[e.axis]);
        next.push_back(a + t * (b - a));
      }
    }
    cur = std::move(next);
  }
  return cur;
}

}  // namespace etalon
