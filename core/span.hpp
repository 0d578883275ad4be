// An interval of arc length along a track, and what is left of one once others are cut
// out of it: the region rule and the curvature segmentation both lay regions out so.
#pragma once

#include <vector>

namespace magnav {

struct Span {
  double lo, hi;  // mm, lo <= hi
};

// [s.lo, s.hi] without the parts the spans in `cut` cover, in order.
inline std::vector<Span> subtract_spans(Span s, const std::vector<Span>& cut) {
  std::vector<Span> out = {s};
  for (const Span& w : cut) {
    std::vector<Span> next;
    for (const Span& a : out) {
      if (w.hi <= a.lo || w.lo >= a.hi) {
        next.push_back(a);
        continue;
      }
      if (w.lo > a.lo) next.push_back({a.lo, w.lo});
      if (w.hi < a.hi) next.push_back({w.hi, a.hi});
    }
    out = next;
  }
  return out;
}

}  // namespace magnav
