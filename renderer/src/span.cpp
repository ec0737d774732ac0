#include "etalon/renderer/span.h"

#include <algorithm>

namespace etalon {
namespace {

inline bool InLess(const Span& a, const Span& b) { return a.in.t < b.in.t; }

// Appends `s` to `out`, joining it with the last span when they overlap or nearly touch.
inline void AppendJoined(SpanList& out, const Span& s, double joinGap) {
  if (!out.empty() && s.in.t <= out.back().out.t + joinGap) {
    if (s.out.t > out.back().out.t) out.back().out = s.out;
    return;
  }
  out.push_back(s);
}

}  // namespace

void SpanUnion(const SpanList& a, const SpanList& b, double joinGap, SpanList& out) {
  out.clear();
  int i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    const Span& s = (j >= b.size() || (i < a.size() && a[i].in.t <= b[j].in.t)) ? a[i++] : b[j++];
    AppendJoined(out, s, joinGap);
  }
}

void SpanUnionAll(SpanList& spans, double joinGap) {
  if (spans.size() < 2) return;
  std::sort(spans.begin(), spans.end(), InLess);
  SpanList merged;
  for (const Span& s : spans) AppendJoined(merged, s, joinGap);
  spans = merged;
}

void SpanIntersect(const SpanList& a, const SpanList& b, double joinGap, SpanList& out) {
  out.clear();
  int i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const Span& x = a[i];
    const Span& y = b[j];
    const SpanEnd& lo = x.in.t >= y.in.t ? x.in : y.in;
    const SpanEnd& hi = x.out.t <= y.out.t ? x.out : y.out;
    const bool thin = x.IsThin() || y.IsThin();
    if (thin ? lo.t <= hi.t + joinGap : hi.t - lo.t > joinGap) {
      if (thin) {
        // A thin surface clipped by a solid keeps its own ends.
        out.push_back(x.IsThin() ? x : y);
      } else {
        out.push_back(Span{lo, hi});
      }
    }
    if (x.out.t < y.out.t)
      ++i;
    else
      ++j;
  }
}

void SpanComplement(const SpanList& a, double t0, double t1, SpanList& out) {
  out.clear();
  SpanEnd start{t0, kClipped, 0, 0, 0};
  for (const Span& s : a) {
    if (s.IsThin()) continue;  // removing a zero-volume set changes nothing (regularised CSG)
    SpanEnd in = s.in;
    in.flip ^= 1;
    if (in.t > start.t) out.push_back(Span{start, in});
    start = s.out;
    start.flip ^= 1;
  }
  if (t1 > start.t) out.push_back(Span{start, SpanEnd{t1, kClipped, 0, 0, 0}});
}

void SpanSubtract(const SpanList& a, const SpanList& b, double joinGap, SpanList& out) {
  if (a.empty() || b.empty()) {
    out = a;
    return;
  }
  SpanList nb;
  SpanComplement(b, -kSpanInf, kSpanInf, nb);
  SpanIntersect(a, nb, joinGap, out);
}

}  // namespace etalon
