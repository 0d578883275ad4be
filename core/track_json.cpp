#include "core/track_json.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/json_reader.hpp"
#include "core/region_rule.hpp"
#include "core/telemetry.hpp"
#include "core/track_crossings.hpp"
#include "core/track_segments.hpp"

namespace magnav {

namespace {

double signed_turn_rad(JsonObject& o) {
  double angle = deg_to_rad(o.number("angle_deg", {.gt = 0.0, .le = 360.0}));
  return o.choice("direction", {"left", "right"}) == "left" ? angle : -angle;
}

// The layout's pose after the pieces so far.
Pose2 end_pose(const Pose2& start, const std::vector<PieceSpec>& specs) {
  if (specs.empty()) return start;
  const Track t = build_track("", start, specs);
  return track_pose_at(t, t.length_mm);
}

// A polyline through points (world frame, mm) as straights joined by vertices, from the
// pose the layout has reached, which must be at its first point. A point repeating the one
// before it is dropped, and `notes` hears which.
void append_polyline(std::vector<PieceSpec>& specs, Pose2& start, bool start_given, const std::vector<Vec2>& given,
                     JsonObject& o, std::vector<std::string>& notes) {
  const DistinctPoints distinct = distinct_points(given);
  const std::vector<Vec2>& pts = distinct.points;
  const std::vector<std::size_t>& repeated = distinct.repeated;
  if (pts.size() < 2) {
    o.fail("points_mm",
           format("a polyline needs at least two distinct points (got %zu of %zu)", pts.size(), given.size()));
  }
  if (!repeated.empty()) notes.push_back(o.path() + "/points_mm: " + repeated_points_note(repeated));
  if (specs.empty() && !start_given) {
    start = {pts[0], std::atan2(pts[1].y_mm - pts[0].y_mm, pts[1].x_mm - pts[0].x_mm)};
  }
  const Pose2 at = end_pose(start, specs);
  if (const double gap = norm(pts[0] - at.position); gap > 1.0) {
    o.fail("points_mm", format("the first point is %.1f mm from where the layout has got to (%.1f, %.1f)", gap,
                               at.position.x_mm, at.position.y_mm));
  }
  PolylinePieces laid = polyline_pieces(pts, at.heading_rad);
  if (laid.turns_back_at) {
    o.fail("points_mm", format("the line turns back on itself at point %zu", *laid.turns_back_at));
  }
  specs.insert(specs.end(), laid.pieces.begin(), laid.pieces.end());
}

std::vector<Vec2> read_points(JsonArray a) {
  std::vector<Vec2> pts;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const JsonArray point = a.array(i);
    if (point.size() != 2) point.fail_here("expected a point [x_mm, y_mm]");
    pts.push_back({point.number(0), point.number(1)});
  }
  return pts;
}

void read_piece(JsonObject o, std::vector<PieceSpec>& specs, Pose2& start, bool start_given,
                std::vector<std::string>& notes) {
  PieceSpec spec;
  std::string kind = o.choice("kind", {"straight", "vertex", "arc", "polyline"});
  if (kind == "polyline") {
    append_polyline(specs, start, start_given, read_points(o.array("points_mm")), o, notes);
    o.finish();
    return;
  }
  if (kind == "straight") {
    spec.kind = PieceKind::straight;
    spec.length_mm = o.number("length_mm", Bounds::positive());
  } else if (kind == "vertex") {
    spec.kind = PieceKind::vertex;
    spec.turn_rad = signed_turn_rad(o);
    if (std::abs(spec.turn_rad) >= kPi) o.fail("angle_deg", "a vertex turns by less than 180 degrees");
  } else {
    spec.kind = PieceKind::arc;
    spec.turn_rad = signed_turn_rad(o);
    // An arc is given by its radius or by its length (exact lengths read better in files).
    bool has_r = o.has("radius_mm"), has_len = o.has("length_mm");
    if (has_r == has_len) o.fail_here("an arc needs exactly one of radius_mm and length_mm");
    spec.length_mm = has_r ? o.number("radius_mm", Bounds::positive()) * std::abs(spec.turn_rad)
                           : o.number("length_mm", Bounds::positive());
  }
  o.finish();
  specs.push_back(spec);
}

TrackRegion read_region(JsonObject o, double length_mm) {
  TrackRegion r;
  r.name = o.string("name");
  const std::string kind =
      o.choice("kind", {"straight", "turn90", "light_zone", "curve", "junction", "branch", "corner"});
  r.kind = *region_kind_from_name(kind);
  // A little slack so that hand-written ends such as 2742 on a 2741.9999 track load.
  const double slack = 1e-6 * std::max(1.0, length_mm);
  r.s_start_mm = o.number("s_start_mm", {.ge = 0.0 - slack, .le = length_mm + slack});
  r.s_end_mm = o.number("s_end_mm", {.gt = r.s_start_mm, .le = length_mm + slack});
  r.s_start_mm = std::max(0.0, r.s_start_mm);
  r.s_end_mm = std::min(length_mm, r.s_end_mm);
  o.finish();
  return r;
}

LightZone read_light_zone(JsonObject o, const Track& track) {
  LightZone z;
  z.name = o.string("name");
  if (o.has("at_s_mm")) {
    if (o.has("x_mm") || o.has("y_mm")) o.fail_here("give the centre as at_s_mm or as x_mm/y_mm, not both");
    z.centre = track_pose_at(track, o.number("at_s_mm", Bounds::closed(0.0, track.length_mm))).position;
  } else {
    z.centre = {o.number("x_mm"), o.number("y_mm")};
  }
  z.radius_mm = o.number("radius_mm", Bounds::positive());
  z.lux = o.number("lux", Bounds::non_negative());
  z.edge_mm = o.number_or("edge_mm", 0.0, {.ge = 0.0, .le = 2.0 * z.radius_mm});
  o.finish();
  return z;
}

// A branch: its pieces laid out from the main line's pose at the fork; where it merges,
// its end must meet the main line there (within 1 mm and 1 degree).
TrackBranch read_branch(JsonObject o, Track& main) {
  TrackBranch b;
  b.name = o.string("name");
  const double limit = main.closed ? main.length_mm : main.length_mm - 1e-9;
  b.from_s_mm = o.number("from_s_mm", {.gt = 0.0, .lt = limit});
  if (auto to = o.optional_number("to_s_mm", {.gt = b.from_s_mm, .le = main.length_mm})) b.to_s_mm = *to;
  Pose2 start = track_pose_at(main, b.from_s_mm);
  JsonArray pieces = o.array("pieces");
  if (pieces.size() == 0) pieces.fail_here("a branch needs at least one piece");
  std::vector<PieceSpec> specs;
  for (std::size_t i = 0; i < pieces.size(); ++i) read_piece(pieces.object(i), specs, start, true, main.load_notes);
  b.path = build_track(b.name, start, specs);
  b.path.line_width_mm = main.line_width_mm;
  if (b.merges()) {
    const Pose2 end = track_pose_at(b.path, b.path.length_mm), there = track_pose_at(main, b.to_s_mm);
    const double gap = norm(end.position - there.position);
    const double turn = std::abs(rad_to_deg(wrap_angle_rad(end.heading_rad - there.heading_rad)));
    if (gap > 1.0 || turn > 1.0) {
      o.fail("to_s_mm",
             format("the branch ends %.1f mm from the main line at %.1f mm and %.1f degrees off its heading (a merge "
                    "must meet it within 1 mm and 1 degree)",
                    gap, b.to_s_mm, turn));
    }
  }
  o.finish();
  return b;
}

TrackTag read_tag(JsonObject o, const Track& main) {
  TrackTag t;
  t.id = static_cast<int>(o.integer("id", 1, 1 << 30));
  const Track* along = &main;
  if (auto name = o.optional_string("branch")) {
    t.branch = *name;
    along = nullptr;
    for (const TrackBranch& b : main.branches)
      if (b.name == *name) along = &b.path;
    if (!along) o.fail("branch", "no branch of that name");
  }
  t.at_s_mm = o.number("at_s_mm", Bounds::closed(0.0, along->length_mm));
  t.position = track_pose_at(*along, t.at_s_mm).position;
  o.finish();
  return t;
}

}  // namespace

Track track_from_json(const nlohmann::json& doc, const std::string& source, const SegmentRule& segments) {
  JsonObject root(doc, source, "");
  std::string name = root.optional_string("name").value_or("track");
  root.optional_string("description");
  const bool closed = root.boolean_or("closed", false);
  Pose2 start;
  const bool start_given = root.has("start");
  if (start_given) {
    JsonObject st = root.object("start");
    start = {{st.number("x_mm"), st.number("y_mm")}, deg_to_rad(st.number_or("heading_deg", 0.0))};
    st.finish();
  }

  JsonArray pieces = root.array("pieces");
  if (pieces.size() == 0) pieces.fail_here("a track needs at least one piece");
  std::vector<PieceSpec> specs;
  std::vector<std::string> notes;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const nlohmann::json& first = doc["pieces"][0];
    const bool polyline_first = first.is_object() && first.contains("kind") && first["kind"] == "polyline";
    if (!start_given && i == 0 && !polyline_first) {
      root.fail("start", "missing required key (only a track that begins with a polyline may leave it out)");
    }
    read_piece(pieces.object(i), specs, start, start_given, notes);
  }
  // A loop may end on a vertex that turns it back onto its start heading.
  if (specs.front().kind == PieceKind::vertex || (specs.back().kind == PieceKind::vertex && !closed)) {
    pieces.fail_here("a track cannot start or end on a vertex");
  }
  for (std::size_t i = 1; i < specs.size(); ++i) {
    if (specs[i].kind == PieceKind::vertex && specs[i - 1].kind == PieceKind::vertex) {
      pieces.fail_here("two vertices in a row: merge them into one");
    }
  }

  Track track = build_track(name, start, specs);
  // A loop must end where it starts (or turn onto the start heading at a final vertex).
  if (const auto fault = closed ? loop_closure_fault(track) : std::nullopt) {
    throw InputError(source + ": /closed: " + *fault);
  }
  track.closed = closed;
  for (const std::string& n : notes) track.load_notes.push_back(source + ": " + n);
  track.line_width_mm = root.number_or("line_width_mm", 15.0, Bounds::positive());
  track.ambient_lux = root.number_or("ambient_lux", 500.0, Bounds::non_negative());
  if (auto regions = root.optional_array("regions")) {
    for (std::size_t i = 0; i < regions->size(); ++i) {
      track.regions.push_back(read_region(regions->object(i), track.length_mm));
    }
  }
  if (auto zones = root.optional_array("light_zones")) {
    for (std::size_t i = 0; i < zones->size(); ++i) {
      track.light_zones.push_back(read_light_zone(zones->object(i), track));
    }
  }
  if (auto branches = root.optional_array("branches")) {
    for (std::size_t i = 0; i < branches->size(); ++i) {
      TrackBranch b = read_branch(branches->object(i), track);
      for (const TrackBranch& other : track.branches)
        if (other.name == b.name) branches->object(i).fail("name", "two branches with this name");
      track.branches.push_back(std::move(b));
    }
  }
  if (auto tags = root.optional_array("tags")) {
    for (std::size_t i = 0; i < tags->size(); ++i) {
      TrackTag t = read_tag(tags->object(i), track);
      for (const TrackTag& other : track.tags)
        if (other.id == t.id) tags->object(i).fail("id", "two tags with this id");
      track.tags.push_back(t);
    }
  }
  // Regions by the declared rule (once the light zones are known), before any listed ones.
  const bool declares_regions = root.has("regions") || root.has("region_rule");
  if (auto rule = root.optional_object("region_rule")) {
    track.regions_from = RegionSource::rule;
    RegionRule r;
    r.turn_before_mm = rule->number_or("turn_before_mm", r.turn_before_mm, Bounds::non_negative());
    r.turn_after_mm = rule->number_or("turn_after_mm", r.turn_after_mm, Bounds::non_negative());
    r.start_transient_mm = rule->number_or("start_transient_mm", r.start_transient_mm, Bounds::non_negative());
    rule->finish();
    std::vector<TrackRegion> regions = regions_by_rule(track, r);
    regions.insert(regions.end(), track.regions.begin(), track.regions.end());
    track.regions = regions;
  }
  // A course that declares none is segmented from its curvature (a track with junctions
  // is scored along the route it drove, whose regions route_track lays out).
  if (!declares_regions && track.branches.empty()) segment_by_curvature(track, segments);
  root.finish();
  return track;
}

void add_region_shape(nlohmann::json& e, const RegionShape& shape) {
  if (shape.turn_deg) {
    e["turn_deg"] = *shape.turn_deg;
    e["direction"] = *shape.turn_deg >= 0.0 ? "left" : "right";
  }
  if (shape.radius_mm) e["radius_mm"] = *shape.radius_mm;
}

nlohmann::json region_json(const TrackRegion& r) {
  nlohmann::json e = {
      {"name", r.name}, {"kind", region_kind_name(r.kind)}, {"s_start_mm", r.s_start_mm}, {"s_end_mm", r.s_end_mm}};
  add_region_shape(e, r.shape);
  return e;
}

nlohmann::json track_layout_json(const Track& track) {
  nlohmann::json j;
  j["name"] = track.name;
  if (track.closed) j["closed"] = true;
  j["length_mm"] = track.length_mm;
  j["line_width_mm"] = track.line_width_mm;
  j["ambient_lux"] = track.ambient_lux;
  j["start"] = {{"x_mm", track.start.position.x_mm},
                {"y_mm", track.start.position.y_mm},
                {"heading_deg", rad_to_deg(track.start.heading_rad)}};
  nlohmann::json pieces = nlohmann::json::array();
  for (const TrackPiece& p : track.pieces) {
    nlohmann::json e = {{"kind", piece_kind_name(p.kind)}, {"s_start_mm", p.s_start_mm},
                        {"s_end_mm", p.s_end_mm},          {"x_mm", p.start.position.x_mm},
                        {"y_mm", p.start.position.y_mm},   {"heading_deg", rad_to_deg(p.start.heading_rad)}};
    if (p.kind != PieceKind::straight) e["turn_deg"] = rad_to_deg(p.turn_rad);
    if (p.kind == PieceKind::arc) e["radius_mm"] = p.radius_mm;
    pieces.push_back(e);
  }
  j["pieces"] = pieces;
  nlohmann::json regions = nlohmann::json::array();
  for (const TrackRegion& r : track.regions) regions.push_back(region_json(r));
  j["regions"] = regions;
  j["regions_from"] = region_source_name(track.regions_from);
  nlohmann::json zones = nlohmann::json::array();
  for (const LightZone& z : track.light_zones) {
    zones.push_back({{"name", z.name},
                     {"x_mm", z.centre.x_mm},
                     {"y_mm", z.centre.y_mm},
                     {"radius_mm", z.radius_mm},
                     {"lux", z.lux},
                     {"edge_mm", z.edge_mm}});
  }
  j["light_zones"] = zones;
  if (!track.branches.empty()) {
    nlohmann::json branches = nlohmann::json::array();
    for (const TrackBranch& b : track.branches) {
      nlohmann::json e = {{"name", b.name}, {"from_s_mm", b.from_s_mm}, {"length_mm", b.path.length_mm}};
      if (b.merges()) e["to_s_mm"] = b.to_s_mm;
      branches.push_back(e);
    }
    j["branches"] = branches;
  }
  if (!track.tags.empty()) {
    nlohmann::json tags = nlohmann::json::array();
    for (const TrackTag& t : track.tags) {
      nlohmann::json e = {{"id", t.id}, {"at_s_mm", t.at_s_mm}, {"x_mm", t.position.x_mm}, {"y_mm", t.position.y_mm}};
      if (!t.branch.empty()) e["branch"] = t.branch;
      tags.push_back(e);
    }
    j["tags"] = tags;
  }
  return j;
}

nlohmann::json track_info_json(const Track& track) {
  nlohmann::json j = track_layout_json(track);
  nlohmann::json crossings = nlohmann::json::array();
  for (const TrackCrossing& c : find_track_crossings(track)) {
    crossings.push_back(
        {{"x_mm", c.at.x_mm}, {"y_mm", c.at.y_mm}, {"s_first_mm", c.s_first_mm}, {"s_second_mm", c.s_second_mm}});
  }
  j["crossings"] = crossings;
  return j;
}

}  // namespace magnav
