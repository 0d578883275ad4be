#include <cmath>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/json_reader.hpp"
#include "core/track_file.hpp"
#include "core/track_json.hpp"
#include "tests/support/test_support.hpp"

namespace magnav {
namespace {

const char* kMinimal = R"({
  "start": {"x_mm": 0, "y_mm": 0},
  "pieces": [{"kind": "straight", "length_mm": 100}, PIECE],
  "regions": [REGION]
})";

std::string make_doc(const std::string& piece, const std::string& region) {
  std::string s = kMinimal;
  s.replace(s.find("PIECE"), 5, piece);
  s.replace(s.find("REGION"), 6, region);
  return s;
}

// Loads a document and returns the error message ("" when it loads).
std::string load_error(const std::string& text) {
  try {
    track_from_json(parse_json_text(text, "t.json"), "t.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kArc = R"({"kind": "arc", "direction": "left", "angle_deg": 90, "radius_mm": 50})";
const std::string kRegion = R"({"name": "a", "kind": "straight", "s_start_mm": 0, "s_end_mm": 100})";

TEST(TrackJson, MinimalDocumentLoads) {
  EXPECT_EQ(load_error(make_doc(kArc, kRegion)), "");
  Track t = track_from_json(parse_json_text(make_doc(kArc, kRegion), "t.json"), "t.json");
  EXPECT_NEAR(t.length_mm, 100 + 50 * kPi / 2, 1e-9);
  EXPECT_NEAR(t.pieces[1].radius_mm, 50, 1e-12);
}

TEST(TrackJson, EachBadInputNamesFileAndPath) {
  struct Case {
    std::string doc, expect;
  };
  const Case cases[] = {
      {make_doc(R"({"kind": "straight", "length_mm": -5})", kRegion), "t.json: /pieces/1/length_mm: must be > 0"},
      {make_doc(R"({"kind": "arc", "direction": "left", "angle_deg": 90, "radius_mm": 0})", kRegion),
       "t.json: /pieces/1/radius_mm: must be > 0"},
      {make_doc(R"({"kind": "straight", "length_mm": "10"})", kRegion),
       "t.json: /pieces/1/length_mm: expected a number, got a string"},
      {make_doc(R"({"kind": "straight"})", kRegion), "t.json: /pieces/1/length_mm: missing required key"},
      {make_doc(R"({"kind": "straight", "length_mm": 5, "lenght_mm": 5})", kRegion),
       "t.json: /pieces/1/lenght_mm: unknown key"},
      {make_doc(R"({"kind": "spiral", "length_mm": 5})", kRegion), "t.json: /pieces/1/kind: must be one of"},
      {make_doc(R"({"kind": "straight", "length_mm": 1e999})", kRegion), "t.json: invalid JSON: number overflow"},
      {make_doc(kArc, R"({"name": "a", "kind": "curve", "s_start_mm": 0, "s_end_mm": 900})"),
       "t.json: /regions/0/s_end_mm: must be <= "},
      {make_doc(kArc, R"({"name": "a", "kind": "curve", "s_start_mm": 50, "s_end_mm": 20})"),
       "t.json: /regions/0/s_end_mm: must be > 50"},
      {make_doc(kArc, R"({"name": "a", "kind": "bend", "s_start_mm": 0, "s_end_mm": 20})"),
       "t.json: /regions/0/kind: must be one of straight, turn90, light_zone, curve"},
      {make_doc(R"({"kind": "arc", "direction": "left", "angle_deg": 90})", kRegion),
       "t.json: /pieces/1: an arc needs exactly one of radius_mm and length_mm"},
      {make_doc(R"({"kind": "vertex", "direction": "up", "angle_deg": 90})", kRegion),
       "t.json: /pieces/1/direction: must be one of left, right"},
      {"[1, 2]", "t.json: /: expected an object, got an array"},
      // No start, and a first piece whose kind is no string (a fuzz find: it threw a JSON
      // library error, not an InputError).
      {R"({"name": "t", "pieces": [{"kind": 90}]})", "t.json: /start: missing required key"},
      {"{\n  \"start\": {\"x_mm\": 0,, }\n}", "t.json:2:"},
  };
  for (const Case& c : cases) {
    std::string err = load_error(c.doc);
    EXPECT_NE(err.find(c.expect), std::string::npos) << "got: " << err << "\nwanted: " << c.expect;
    EXPECT_EQ(err.find('\n'), std::string::npos) << "one line: " << err;
  }
}

TEST(TrackJson, CommentKeysAreIgnored) {
  std::string doc = make_doc(R"({"kind": "straight", "length_mm": 5, "_note": "from the paper"})", kRegion);
  EXPECT_EQ(load_error(doc), "");
}

TEST(TrackJson, MissingFileIsAnInputError) {
  try {
    load_track_file("/nonexistent/track.json");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/track.json: cannot open"), std::string::npos);
  }
}

TEST(TrackJson, InfoListsPiecesAndRegions) {
  Track t = load_track_file(test::source_path("scenarios/tracks/paper.json"));
  nlohmann::json info = track_info_json(t);
  EXPECT_NEAR(info["length_mm"].get<double>(), 2742, 0.01);
  ASSERT_EQ(info["pieces"].size(), 7u);
  EXPECT_EQ(info["pieces"][1]["kind"], "vertex");
  EXPECT_DOUBLE_EQ(info["pieces"][1]["s_start_mm"].get<double>(), 404);
  EXPECT_EQ(info["regions"].size(), t.regions.size());
  EXPECT_EQ(info["light_zones"][0]["lux"], 12000);
}

// A loop whose start is a vertex: that corner's window runs on across the start line, its
// lead-in a region of the same name at the lap's end, and the last straight ends where the
// lead-in begins. By the region rule (a track file) and from the curvature (a course of
// points) alike, wherever the loop's other corners are.
TEST(TrackJson, AWindowAcrossTheStartOfALoopGoesOnOverIt) {
  const Track rule =
      track_from_json(parse_json_text(R"({"name": "square", "start": {"x_mm": 0, "y_mm": 0}, "closed": true,
      "pieces": [{"kind": "straight", "length_mm": 800}, {"kind": "vertex", "direction": "left", "angle_deg": 90},
                 {"kind": "straight", "length_mm": 800}, {"kind": "vertex", "direction": "left", "angle_deg": 90},
                 {"kind": "straight", "length_mm": 800}, {"kind": "vertex", "direction": "left", "angle_deg": 90},
                 {"kind": "straight", "length_mm": 800}, {"kind": "vertex", "direction": "left", "angle_deg": 90}],
      "region_rule": {"turn_before_mm": 50, "turn_after_mm": 150, "start_transient_mm": 0}})",
                                      "square.json"),
                      "square.json");
  const Track points = track_from_points({{0, 0}, {800, 0}, {800, 800}, {0, 800}, {0, 0}}, "square", "square.csv");
  for (const Track* t : {&rule, &points}) {
    const double L = t->length_mm;
    ASSERT_NEAR(L, 3200, 1e-6);
    // The vertex at s = 0 (= L): its region holds 3150 .. 3200 and 0 .. 150, one name.
    std::string at_start, at_end, last_straight_to;
    for (const TrackRegion& r : t->regions) {
      if (region_holds(r, 100, L)) at_start = r.name;
      if (region_holds(r, L - 20, L)) at_end = r.name;
      if (region_holds(r, L - 80, L)) last_straight_to = r.name;
    }
    EXPECT_FALSE(at_start.empty()) << t->name;
    EXPECT_EQ(at_start, at_end) << "the corner at the start line on both sides of it";
    EXPECT_NE(at_end, last_straight_to) << "the last straight ends 50 mm before the vertex";
    for (const TrackRegion& r : t->regions) {
      if (r.name != at_start) continue;
      EXPECT_TRUE(r.kind == RegionKind::turn90 || r.kind == RegionKind::corner) << r.name;
      EXPECT_TRUE(std::abs(r.s_start_mm - (L - 50)) < 1e-6 || std::abs(r.s_start_mm) < 1e-6) << r.s_start_mm;
    }
  }
}

// A course of points is laid out as the same polyline whether it comes as points or as a
// JSON track's polyline piece: the same pieces, to the last bit. A point that turns the
// line back on itself is refused by its number in the list as given (repeats counted).
TEST(TrackJson, PointsAndAJsonPolylineLayTheSameLineAndAFoldIsNamedByItsGivenNumber) {
  const std::vector<Vec2> pts = {{0, 0}, {300, 20}, {300, 20}, {650, 260}, {700, 900}, {120, 1010}};
  nlohmann::json doc_points = nlohmann::json::array();
  for (const Vec2& q : pts) doc_points.push_back({q.x_mm, q.y_mm});
  const nlohmann::json doc = {{"name", "p"}, {"pieces", {{{"kind", "polyline"}, {"points_mm", doc_points}}}}};
  const Track from_json = track_from_json(doc, "p.json");
  const Track from_points = track_from_points(pts, "p", "p.csv");
  ASSERT_EQ(from_json.pieces.size(), from_points.pieces.size());
  for (std::size_t i = 0; i < from_json.pieces.size(); ++i) {
    EXPECT_EQ(from_json.pieces[i].kind, from_points.pieces[i].kind) << i;
    EXPECT_EQ(from_json.pieces[i].s_end_mm, from_points.pieces[i].s_end_mm) << i;
    EXPECT_EQ(from_json.pieces[i].turn_rad, from_points.pieces[i].turn_rad) << i;
  }
  ASSERT_EQ(from_points.load_notes.size(), 1u);
  EXPECT_EQ(from_points.load_notes[0], "p.csv: point 3 repeats the one before it (dropped)");
  // Back along the way it came at the 5th given point (the 4th distinct one).
  std::vector<Vec2> folded = pts;
  folded.insert(folded.begin() + 5, Vec2{650, 260});
  try {
    track_from_points(folded, "f", "f.csv");
    ADD_FAILURE() << "a fold was laid out";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "f.csv: the line turns back on itself at point 5");
  }
}

}  // namespace
}  // namespace magnav
