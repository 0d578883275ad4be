#include "core/track_segments.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/region_rule.hpp"

namespace magnav {

namespace {

// A piece that turns the line: a vertex (lo == hi) or an arc.
struct Turn {
  double lo, hi, turn_rad;
  bool vertex;
};

// The track's turns in order of s; on a loop also a lap before and a lap after, so that a
// window near the start line sees the turns across it.
std::vector<Turn> turns_of(const Track& t) {
  std::vector<Turn> one;
  for (const TrackPiece& p : t.pieces) {
    if (p.kind != PieceKind::straight && p.turn_rad != 0.0) {
      one.push_back({p.s_start_mm, p.s_end_mm, p.turn_rad, p.kind == PieceKind::vertex});
    }
  }
  if (!t.closed) return one;
  std::vector<Turn> laps;
  for (const double shift : {-t.length_mm, 0.0, t.length_mm}) {
    for (Turn u : one) laps.push_back({u.lo + shift, u.hi + shift, u.turn_rad, u.vertex});
  }
  return laps;
}

// The heading's change from the first turn up to s: the vertices at or before s, the arcs
// by how much of them lies before it. turn_between(a, b) is then the turn over (a, b].
class HeadingProfile {
 public:
  explicit HeadingProfile(const std::vector<Turn>& turns) : turns_(turns), before_(turns.size() + 1, 0.0) {
    for (std::size_t k = 0; k < turns.size(); ++k) before_[k + 1] = before_[k] + turns[k].turn_rad;
  }
  double at(double s) const {
    // The turns do not overlap: only the last one starting at or before s can be partial.
    const auto k = static_cast<std::size_t>(
        std::upper_bound(turns_.begin(), turns_.end(), s, [](double x, const Turn& u) { return x < u.lo; }) -
        turns_.begin());
    if (k == 0) return 0.0;
    const Turn& u = turns_[k - 1];
    if (u.vertex || s >= u.hi) return before_[k];
    return before_[k - 1] + u.turn_rad * (s - u.lo) / (u.hi - u.lo);
  }
  double turn_between(double a, double b) const { return at(b) - at(a); }

 private:
  const std::vector<Turn>& turns_;
  std::vector<double> before_;  // before_[k]: the turns of the first k
};

// A corner: the span of its turns (a point for one vertex) and how far it turns.
struct Corner {
  Span core;
  double turn_rad;
};

int sign_of(double x) { return x > 0.0 ? 1 : (x < 0.0 ? -1 : 0); }

// Corners: windows of corner_length_mm (on a grid of at most 1 mm) that turn at least
// corner_turn_deg, one way, grouped where they follow on; each group's corner is the
// shortest run of its turns (one way) that carries 90 % of their turn, so a curve's
// points beside a sharp vertex stay the curve's.
std::vector<Corner> find_corners(const Track& t, const std::vector<Turn>& turns, const SegmentRule& rule) {
  const double Lc = rule.corner_length_mm, need = deg_to_rad(rule.corner_turn_deg) - 1e-9;
  // (At most two million steps: a track kilometres long is scanned more coarsely.)
  const double h = std::max(std::min(1.0, Lc / 40.0), (t.length_mm + Lc) / 2e6);
  const HeadingProfile heading(turns);
  std::vector<Corner> out;
  const auto close_group = [&](double a, double b, int sign) {
    struct Part {
      double lo, hi, turn;
    };
    std::vector<Part> parts;
    for (const Turn& u : turns) {
      if (sign_of(u.turn_rad) != sign) continue;
      if (u.vertex && u.lo > a && u.lo <= b) parts.push_back({u.lo, u.lo, u.turn_rad});
      if (!u.vertex && u.hi > a && u.lo < b) {
        const double lo = std::max(a, u.lo), hi = std::min(b, u.hi);
        parts.push_back({lo, hi, u.turn_rad * (hi - lo) / (u.hi - u.lo)});
      }
    }
    if (parts.empty()) return;
    double total = 0.0;
    for (const Part& p : parts) total += std::abs(p.turn);
    std::size_t first = 0, last = parts.size();  // [first, last)
    double kept = total;
    while (last - first > 1) {
      const double f = std::abs(parts[first].turn), l = std::abs(parts[last - 1].turn);
      const bool drop_first = kept - f >= 0.9 * total, drop_last = kept - l >= 0.9 * total;
      if (!drop_first && !drop_last) break;
      if (drop_first && (!drop_last || f <= l)) {
        kept -= f, ++first;
      } else {
        kept -= l, --last;
      }
    }
    double turn = 0.0;
    for (std::size_t k = first; k < last; ++k) turn += parts[k].turn;
    const Span core{parts[first].lo, parts[last - 1].hi};
    // On a loop each corner is found once, in the lap [0, length).
    if (t.closed && (core.lo < 0.0 || core.lo >= t.length_mm)) return;
    out.push_back({core, turn});
  };
  int group_sign = 0;
  double group_a = 0.0, group_b = 0.0;
  const long steps = static_cast<long>(std::ceil((t.length_mm + Lc) / h));
  for (long k = 0; k <= steps; ++k) {
    const double x = -Lc + static_cast<double>(k) * h;
    const double turn = x < t.length_mm ? heading.turn_between(x, x + Lc) : 0.0;
    const int sign = std::abs(turn) >= need ? sign_of(turn) : 0;
    if (sign != group_sign && group_sign != 0) close_group(group_a, group_b + Lc, group_sign);
    if (sign != 0 && sign != group_sign) group_a = x;
    if (sign != 0) group_b = x;
    group_sign = sign;
  }
  if (group_sign != 0) close_group(group_a, group_b + Lc, group_sign);
  std::sort(out.begin(), out.end(), [](const Corner& x, const Corner& y) { return x.core.lo < y.core.lo; });
  return out;
}

// The turns outside the corners: a corner's vertices left out, an arc less its parts in a
// corner (one tight enough to be a corner).
std::vector<Turn> bends_of(const std::vector<Turn>& turns, std::vector<Corner> corners) {
  std::sort(corners.begin(), corners.end(), [](const Corner& x, const Corner& y) { return x.core.lo < y.core.lo; });
  std::vector<Turn> out;
  for (const Turn& u : turns) {
    std::vector<Span> left = {{u.lo, u.hi}};
    // Only the corners that can reach the turn (their cores do not overlap: in order of
    // start, they are in order of end too).
    const auto from =
        std::partition_point(corners.begin(), corners.end(), [&](const Corner& c) { return c.core.hi < u.lo; });
    for (auto it = from; it != corners.end() && it->core.lo <= u.hi; ++it) {
      const Corner& c = *it;
      std::vector<Span> next;
      for (const Span& a : left) {
        const bool apart = u.vertex ? (a.lo < c.core.lo || a.lo > c.core.hi) : (c.core.hi <= a.lo || c.core.lo >= a.hi);
        if (apart) {
          next.push_back(a);
          continue;
        }
        if (u.vertex) continue;
        if (c.core.lo > a.lo) next.push_back({a.lo, c.core.lo});
        if (c.core.hi < a.hi) next.push_back({c.core.hi, a.hi});
      }
      left = next;
    }
    for (const Span& a : left) {
      out.push_back({a.lo, a.hi, u.vertex ? u.turn_rad : u.turn_rad * (a.hi - a.lo) / (u.hi - u.lo), u.vertex});
    }
  }
  return out;
}

// The curves: from the line's curvature averaged over window_mm (the heading's change
// across the window over its length), on a grid of at most 1 mm. A curve is a stretch
// where it is at least 1 / straight_radius_mm one way (with the half window either side
// that the averaging spreads it over, up to a curve the other way: there, where the
// average crosses zero). Its ends: where its quarter and three-quarter turns lie, spread
// out as a circular arc's would be (s25 - (s75 - s25) / 2 and s75 + (s75 - s25) / 2, which
// a sampled arc's points and their noise hardly move), then onto the nearest turn's place
// (a point of the course, an arc's end) within a quarter window. Kept when it turns at
// least curve_turn_deg in all.
struct Curve {
  Span span;
  double turn_rad;
};

std::vector<Curve> find_curves(const Track& t, const std::vector<Turn>& bends, const SegmentRule& rule) {
  const HeadingProfile heading(bends);
  const double L = t.length_mm, w = rule.window_mm, bend = 1.0 / rule.straight_radius_mm;
  const double h = std::max(std::min(1.0, L / 1000.0), L / 2e6);  // at most two million points
  const std::size_t n = static_cast<std::size_t>(std::ceil(L / h)) + 1;
  const auto at = [&](std::size_t k) { return std::min(L, static_cast<double>(k) * h); };
  std::vector<double> curvature(n);
  for (std::size_t k = 0; k < n; ++k) curvature[k] = heading.turn_between(at(k) - w / 2.0, at(k) + w / 2.0) / w;
  // Runs of grid points bending one way, [first, last]; one way again after a gap shorter
  // than the window (a dip the averaging cannot resolve) is the same run.
  struct Run {
    int sign;
    std::size_t first, last;
  };
  std::vector<Run> runs;
  for (std::size_t k = 0; k < n; ++k) {
    const int sign = std::abs(curvature[k]) >= bend ? sign_of(curvature[k]) : 0;
    if (sign == 0) continue;
    if (!runs.empty() && runs.back().sign == sign && at(k) - at(runs.back().last) < w) {
      runs.back().last = k;
    } else {
      runs.push_back({sign, k, k});
    }
  }
  std::vector<double> places;  // where the turns are: a curve's ends go to one of them
  for (const Turn& u : bends) places.insert(places.end(), {u.lo, u.hi});
  std::sort(places.begin(), places.end());
  const auto snap = [&](double s) {
    const auto it = std::lower_bound(places.begin(), places.end(), s);
    double best = s, d = w / 4.0;
    if (it != places.end() && *it - s <= d) best = *it, d = *it - s;
    if (it != places.begin() && s - *(it - 1) < d) best = *(it - 1);
    return best;
  };
  // Where the turn since `lo` first reaches `part` of `total`: within an arc by its
  // length, within a vertex over the half of the gap to each neighbouring turn (the
  // nearer's, both sides: a sampled curve's points then read as a continuous turn).
  const auto where_turned = [&](double lo, double hi, double total, double part) {
    const double target = part * total;
    double sum = 0.0;
    const auto first = std::partition_point(bends.begin(), bends.end(), [&](const Turn& u) { return u.hi <= lo; });
    for (auto k = static_cast<std::size_t>(first - bends.begin()); k < bends.size() && bends[k].lo <= hi; ++k) {
      const Turn& u = bends[k];
      if (u.hi <= lo) continue;
      const double part_lo = std::max(lo, u.lo), part_hi = std::min(hi, u.hi);
      const double turn = u.vertex ? u.turn_rad : u.turn_rad * (part_hi - part_lo) / (u.hi - u.lo);
      if (std::abs(sum + turn) >= std::abs(target) && sign_of(turn) == sign_of(total)) {
        const double f = (target - sum) / turn;
        if (!u.vertex) return part_lo + f * (part_hi - part_lo);
        const double before = k > 0 ? u.lo - bends[k - 1].hi : w,
                     after = k + 1 < bends.size() ? bends[k + 1].lo - u.lo : w;
        const double half = std::min({before, after, w}) / 2.0;
        return std::clamp(u.lo - half + f * 2.0 * half, lo, hi);
      }
      sum += turn;
    }
    return hi;
  };
  // Only runs that turn enough to be curves meet one another (noise in a course's points
  // leaves short runs both ways on a straight, each turning a degree or two).
  const auto run_turn = [&](const Run& run) {
    return heading.turn_between(std::max(0.0, at(run.first) - w / 2.0), std::min(L, at(run.last) + w / 2.0));
  };
  std::erase_if(runs, [&](const Run& run) { return std::abs(run_turn(run)) < deg_to_rad(rule.curve_turn_deg) - 1e-9; });
  std::vector<Curve> out;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const Run& run = runs[r];
    // Where it meets a curve the other way (an S-bend): the zero crossing between them.
    const auto crossing = [&](std::size_t from, std::size_t to) {
      for (std::size_t k = from; k < to; ++k) {
        if (sign_of(curvature[k]) != sign_of(curvature[from])) return at(k);
      }
      return (at(from) + at(to)) / 2.0;
    };
    const bool meets_before = r > 0 && runs[r - 1].sign != run.sign && at(run.first) - at(runs[r - 1].last) < w;
    const bool meets_after =
        r + 1 < runs.size() && runs[r + 1].sign != run.sign && at(runs[r + 1].first) - at(run.last) < w;
    const double from = meets_before ? crossing(runs[r - 1].last, run.first) : std::max(0.0, at(run.first) - w / 2.0);
    const double to = meets_after ? crossing(run.last, runs[r + 1].first) : std::min(L, at(run.last) + w / 2.0);
    const double total = heading.turn_between(from, to);
    const double q1 = where_turned(from, to, total, 0.25), q3 = where_turned(from, to, total, 0.75);
    const double lo = snap(meets_before ? from : std::max(from, q1 - (q3 - q1) / 2.0));
    const double hi = snap(meets_after ? to : std::min(to, q3 + (q3 - q1) / 2.0));
    // (lo itself included: a curve's first point turns it.)
    const double turn = heading.turn_between(std::nextafter(lo, -INFINITY), hi);
    if (hi > lo && std::abs(turn) >= deg_to_rad(rule.curve_turn_deg) - 1e-9) out.push_back({{lo, hi}, turn});
  }
  return out;
}

}  // namespace

std::vector<TrackRegion> segments_from_curvature(const Track& t, const SegmentRule& rule) {
  const double L = t.length_mm;
  const std::vector<Turn> turns = turns_of(t);
  const std::vector<Corner> corners = find_corners(t, turns, rule);
  // (On a loop each corner stands for its copies a lap either way, which turns_of has.)
  std::vector<Corner> every_lap = corners;
  if (t.closed) {
    for (const Corner& c : corners) {
      for (const double shift : {-L, L}) every_lap.push_back({{c.core.lo + shift, c.core.hi + shift}, c.turn_rad});
    }
  }
  const std::vector<Curve> curves = find_curves(t, bends_of(turns, every_lap), rule);

  std::vector<TrackRegion> out;
  std::vector<Span> taken;  // what the corners, curves and light zones cover
  // Each corner's window, cut where it would run into the next corner's (half way between
  // their turns), and at least 1 mm long.
  // On a loop the corners before the first and after the last are the last and the first a
  // lap away, and a window across the start line goes on over it: the part beyond is a
  // region of the same corner at the lap's other end. Corners are named here, in order of
  // their turn; curves and straights once every region is laid out.
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const Corner& c = corners[k];
    const std::size_t n = corners.size();
    double lo = c.core.lo - rule.corner_before_mm, hi = c.core.hi + rule.corner_after_mm;
    if (k > 0 || (t.closed && n > 1)) {
      const double prev_hi = k > 0 ? corners[k - 1].core.hi : corners[n - 1].core.hi - L;
      lo = std::max(lo, std::min(c.core.lo, (prev_hi + c.core.lo) / 2.0));
    }
    if (k + 1 < n || (t.closed && n > 1)) {
      const double next_lo = k + 1 < n ? corners[k + 1].core.lo : corners[0].core.lo + L;
      hi = std::min(hi, std::max(c.core.hi, (c.core.hi + next_lo) / 2.0));
    }
    if (hi - lo < 1.0) lo = (lo + hi) / 2.0 - 0.5, hi = lo + 1.0;
    const std::string name = "corner " + std::to_string(k + 1);
    const RegionShape shape{rad_to_deg(c.turn_rad), std::nullopt};
    const auto piece = [&](double a, double b) {
      if (b <= a) return;
      out.push_back({name, RegionKind::corner, a, b, shape});
      taken.push_back({a, b});
    };
    if (t.closed && lo < 0.0) piece(L + lo, L);
    if (t.closed && hi > L) piece(0.0, hi - L);
    piece(std::max(0.0, lo), std::min(L, hi));
  }
  // Each curve less the corners' windows; each part its own turn and mean radius.
  const std::vector<Span> corner_windows = taken;
  for (const Curve& c : curves) {
    for (const Span& part : subtract_spans({std::max(0.0, c.span.lo), std::min(L, c.span.hi)}, corner_windows)) {
      if (part.hi - part.lo < 1.0) continue;
      const double share = (part.hi - part.lo) / (c.span.hi - c.span.lo);
      const double turn = c.turn_rad * share;
      out.push_back(
          {"", RegionKind::curve, part.lo, part.hi, {rad_to_deg(turn), (part.hi - part.lo) / std::abs(turn)}});
      taken.push_back(part);
    }
  }
  for (const Span& part : subtract_spans({0.0, L}, taken)) {
    if (part.hi - part.lo > 0.0) out.push_back({"", RegionKind::straight, part.lo, part.hi, {}});
  }
  const auto by_s = [](const TrackRegion& x, const TrackRegion& y) { return x.s_start_mm < y.s_start_mm; };
  std::sort(out.begin(), out.end(), by_s);
  // A straight shorter than a corner's length between two bends (an S-bend's inflection,
  // a gap a rounding leaves) is no segment of its own: half of it to each.
  for (std::size_t k = 1; k + 1 < out.size();) {
    const TrackRegion& r = out[k];
    if (r.kind != RegionKind::straight || r.s_end_mm - r.s_start_mm >= rule.corner_length_mm) {
      ++k;
      continue;
    }
    const double mid = (r.s_start_mm + r.s_end_mm) / 2.0;
    out[k - 1].s_end_mm = mid;
    out[k + 1].s_start_mm = mid;
    out.erase(out.begin() + static_cast<std::ptrdiff_t>(k));
  }
  // The light zones over the rest: the straights leave them out, as region_rule's do.
  std::vector<Span> lit;
  for (std::size_t k = 0; k < t.light_zones.size(); ++k) {
    if (const auto span = lit_span_mm(t, t.light_zones[k])) {
      out.push_back({t.light_zones.size() > 1 ? "light zone " + std::to_string(k + 1) : "light zone",
                     RegionKind::light_zone,
                     span->lo,
                     span->hi,
                     {}});
      lit.push_back(*span);
    }
  }
  std::vector<TrackRegion> cut;
  for (const TrackRegion& r : out) {
    if (r.kind != RegionKind::straight) {
      cut.push_back(r);
      continue;
    }
    for (const Span& part : subtract_spans({r.s_start_mm, r.s_end_mm}, lit)) {
      if (part.hi - part.lo >= 1.0) cut.push_back({"", RegionKind::straight, part.lo, part.hi, {}});
    }
  }
  out = std::move(cut);
  std::stable_sort(out.begin(), out.end(), by_s);
  int curve = 0, straight = 0;
  for (TrackRegion& r : out) {
    if (r.kind == RegionKind::curve) r.name = "curve " + std::to_string(++curve);
    if (r.kind == RegionKind::straight) r.name = "straight " + std::to_string(++straight);
  }
  return out;
}

void segment_by_curvature(Track& track, const SegmentRule& rule) {
  SegmentRule used = rule;
  if (used.window_mm <= 0.0) used.window_mm = kSegmentWindowMm;
  const double scale =
      used.length_scale > 0.0 ? used.length_scale : std::max(1.0, track.line_width_mm / kSegmentRuleLineWidthMm);
  for (double* length :
       {&used.corner_length_mm, &used.corner_before_mm, &used.corner_after_mm, &used.straight_radius_mm}) {
    *length *= scale;
  }
  used.length_scale = 1.0;  // the lengths as used
  track.regions = segments_from_curvature(track, used);
  track.regions_from = RegionSource::curvature;
  track.segment_rule = used;
}

}  // namespace magnav
