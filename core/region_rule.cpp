#include "core/region_rule.hpp"

#include <algorithm>
#include <optional>
#include <string>

namespace magnav {

namespace {

std::string numbered(const char* base, int k, int count) {
  return count > 1 ? std::string(base) + " " + std::to_string(k) : base;
}

}  // namespace

std::optional<Span> lit_span_mm(const Track& t, const LightZone& z) {
  std::optional<Span> s;
  const double step = std::max(1.0, t.length_mm / 2e6);  // 1 mm, coarser on a track kilometres long
  for (double x = 0; x <= t.length_mm; x += step) {
    if (norm(track_pose_at(t, x).position - z.centre) <= z.radius_mm) {
      if (!s) s = Span{x, x};
      s->hi = x;
    }
  }
  return s;
}

std::vector<TrackRegion> regions_by_rule(const Track& t, const RegionRule& rule) {
  std::vector<TrackRegion> out;
  std::vector<Span> windows;
  const double L = t.length_mm;
  const auto add_piece = [&](const std::string& name, RegionKind kind, double lo, double hi, const RegionShape& shape) {
    if (hi - lo < 1.0) return;
    out.push_back({name, kind, lo, hi, shape});
    windows.push_back({lo, hi});
  };
  // A window past either end: cut there on an open track; on a loop it goes on across the
  // start line, the part over it a region of the same name at the lap's other end.
  const auto add = [&](const std::string& name, RegionKind kind, double lo, double hi, RegionShape shape) {
    if (t.closed && lo < 0.0) add_piece(name, kind, L + lo, L, shape);
    if (t.closed && hi > L) add_piece(name, kind, 0.0, hi - L, shape);
    add_piece(name, kind, std::max(0.0, lo), std::min(L, hi), shape);
  };
  int vertices = 0, arcs = 0;
  for (const TrackPiece& p : t.pieces) vertices += p.kind == PieceKind::vertex, arcs += p.kind == PieceKind::arc;
  int v = 0, a = 0;
  for (const TrackPiece& p : t.pieces) {
    const double turn_deg = rad_to_deg(p.turn_rad);
    if (p.kind == PieceKind::vertex) {
      add("turn " + std::to_string(++v), RegionKind::turn90, p.s_start_mm - rule.turn_before_mm,
          p.s_start_mm + rule.turn_after_mm, {turn_deg, std::nullopt});
    }
    if (p.kind == PieceKind::arc)
      add(numbered("curve", ++a, arcs), RegionKind::curve, p.s_start_mm, p.s_end_mm, {turn_deg, p.radius_mm});
  }
  for (std::size_t k = 0; k < t.light_zones.size(); ++k) {
    if (const auto s = lit_span_mm(t, t.light_zones[k])) {
      add(numbered("light zone", static_cast<int>(k) + 1, static_cast<int>(t.light_zones.size())),
          RegionKind::light_zone, s->lo, s->hi, {});
    }
  }
  char letter = 'A';
  for (const TrackPiece& p : t.pieces) {
    if (p.kind != PieceKind::straight) continue;
    for (const Span& s : subtract_spans({std::max(p.s_start_mm, rule.start_transient_mm), p.s_end_mm}, windows)) {
      if (s.hi - s.lo < 1.0) continue;
      out.push_back({std::string("straight ") + letter, RegionKind::straight, s.lo, s.hi, {}});
      letter = letter == 'Z' ? 'Z' : static_cast<char>(letter + 1);
    }
  }
  std::sort(out.begin(), out.end(),
            [](const TrackRegion& x, const TrackRegion& y) { return x.s_start_mm < y.s_start_mm; });
  return out;
}

}  // namespace magnav
