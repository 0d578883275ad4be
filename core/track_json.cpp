#include "core/track_json.hpp"

#include <cmath>

#include "core/json_reader.hpp"

namespace magnav {

namespace {

double signed_turn_rad(JsonObject& o) {
  double angle = deg_to_rad(o.number("angle_deg", {.gt = 0.0, .le = 360.0}));
  return o.choice("direction", {"left", "right"}) == "left" ? angle : -angle;
}

PieceSpec read_piece(JsonObject o) {
  PieceSpec spec;
  std::string kind = o.choice("kind", {"straight", "vertex", "arc"});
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
  return spec;
}

TrackRegion read_region(JsonObject o, double length_mm) {
  TrackRegion r;
  r.name = o.string("name");
  std::string kind = o.choice("kind", {"straight", "turn90", "light_zone", "curve"});
  r.kind = kind == "straight" ? RegionKind::straight
           : kind == "turn90" ? RegionKind::turn90
           : kind == "light_zone" ? RegionKind::light_zone
                                  : RegionKind::curve;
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

}  // namespace

Track track_from_json(const nlohmann::json& doc, const std::string& source) {
  JsonObject root(doc, source, "");
  std::string name = root.optional_string("name").value_or("track");
  root.optional_string("description");
  JsonObject st = root.object("start");
  Pose2 start{{st.number("x_mm"), st.number("y_mm")}, deg_to_rad(st.number_or("heading_deg", 0.0))};
  st.finish();

  JsonArray pieces = root.array("pieces");
  if (pieces.size() == 0) pieces.fail_here("a track needs at least one piece");
  std::vector<PieceSpec> specs;
  for (std::size_t i = 0; i < pieces.size(); ++i) specs.push_back(read_piece(pieces.object(i)));
  if (specs.front().kind == PieceKind::vertex || specs.back().kind == PieceKind::vertex) {
    pieces.fail_here("a track cannot start or end on a vertex");
  }
  for (std::size_t i = 1; i < specs.size(); ++i) {
    if (specs[i].kind == PieceKind::vertex && specs[i - 1].kind == PieceKind::vertex) {
      pieces.object(i).fail_here("two vertices in a row: merge them into one");
    }
  }

  Track track = build_track(name, start, specs);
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
  root.finish();
  return track;
}

Track load_track_file(const std::string& path) {
  return track_from_json(parse_json_file(path), path);
}

nlohmann::json track_info_json(const Track& track) {
  nlohmann::json j;
  j["name"] = track.name;
  j["length_mm"] = track.length_mm;
  j["line_width_mm"] = track.line_width_mm;
  j["ambient_lux"] = track.ambient_lux;
  j["start"] = {{"x_mm", track.start.position.x_mm},
                {"y_mm", track.start.position.y_mm},
                {"heading_deg", rad_to_deg(track.start.heading_rad)}};
  nlohmann::json pieces = nlohmann::json::array();
  for (const TrackPiece& p : track.pieces) {
    nlohmann::json e = {{"kind", piece_kind_name(p.kind)},
                        {"s_start_mm", p.s_start_mm},
                        {"s_end_mm", p.s_end_mm},
                        {"x_mm", p.start.position.x_mm},
                        {"y_mm", p.start.position.y_mm},
                        {"heading_deg", rad_to_deg(p.start.heading_rad)}};
    if (p.kind != PieceKind::straight) e["turn_deg"] = rad_to_deg(p.turn_rad);
    if (p.kind == PieceKind::arc) e["radius_mm"] = p.radius_mm;
    pieces.push_back(e);
  }
  j["pieces"] = pieces;
  nlohmann::json regions = nlohmann::json::array();
  for (const TrackRegion& r : track.regions) {
    regions.push_back({{"name", r.name},
                       {"kind", region_kind_name(r.kind)},
                       {"s_start_mm", r.s_start_mm},
                       {"s_end_mm", r.s_end_mm}});
  }
  j["regions"] = regions;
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
  return j;
}

}  // namespace magnav
