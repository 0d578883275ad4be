#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/track_file.hpp"
#include "core/track_json.hpp"
#include "core/track_route.hpp"
#include "tests/support/test_support.hpp"

namespace magnav {
namespace {

Track junctions() { return load_track_file(test::source_path("scenarios/tracks/junctions.json")); }

double heading_gap_deg(double a, double b) { return std::abs(rad_to_deg(wrap_angle_rad(a - b))); }

// Cutting a layout anywhere and laying the cut pieces out from the pose there lands where
// the whole layout is at the cut's end: the route builder's splice is exact.
TEST(TrackRoute, PiecesBetweenTwoArcLengthsLayOutTheSameLine) {
  const Track t = load_track_file(test::source_path("scenarios/tracks/paper.json"));
  // Cuts inside pieces and exactly at the track's own vertices (read from it).
  std::vector<double> vertices;
  for (const TrackPiece& p : t.pieces)
    if (p.kind == PieceKind::vertex) vertices.push_back(p.s_start_mm);
  ASSERT_GE(vertices.size(), 2u);
  for (double s0 : {0.0, 120.0, vertices[0], 1700.3}) {
    for (double s1 : {600.0, vertices[1], 2000.0, t.length_mm}) {
      if (s1 <= s0) continue;
      const Track part = build_track("part", track_pose_at(t, s0), piece_specs_between(t, s0, s1));
      EXPECT_NEAR(part.length_mm, s1 - s0, 1e-9);
      const Pose2 want = track_pose_at(t, s1), got = track_pose_at(part, part.length_mm);
      EXPECT_LT(norm(want.position - got.position), 1e-6) << s0 << " .. " << s1;
      EXPECT_LT(heading_gap_deg(want.heading_rad, got.heading_rad), 1e-6) << s0 << " .. " << s1;
    }
  }
}

// The bundled junction track: two forks (one merging back), tags on the main line and the
// branches at the arc lengths declared, the merge meeting the main line.
TEST(TrackRoute, TheJunctionTrackLoadsItsBranchesAndTags) {
  const Track t = junctions();
  ASSERT_EQ(t.branches.size(), 2u);
  const TrackBranch* bypass = find_branch(t, "bypass");
  ASSERT_NE(bypass, nullptr);
  EXPECT_TRUE(bypass->merges());
  EXPECT_FALSE(find_branch(t, "spur")->merges());
  EXPECT_LT(
      norm(track_pose_at(bypass->path, bypass->path.length_mm).position - track_pose_at(t, bypass->to_s_mm).position),
      1.0);
  ASSERT_EQ(t.tags.size(), 5u);
  for (const TrackTag& tag : t.tags) {
    const Track& along = tag.branch.empty() ? t : find_branch(t, tag.branch)->path;
    EXPECT_LT(norm(tag.position - track_pose_at(along, tag.at_s_mm).position), 1e-9) << tag.id;
  }
}

// A route is an ordinary track: along the main line, the bypass's length instead of the
// stretch it bypasses, or ending at the spur's end; the tags it passes at its own arc length.
TEST(TrackRoute, ARouteFollowsTheBranchesTakenAndCarriesItsTags) {
  const Track t = junctions();
  const TrackBranch& bypass = *find_branch(t, "bypass");
  const TrackBranch& spur = *find_branch(t, "spur");

  const Track main_only = route_track(t, {});
  EXPECT_NEAR(main_only.length_mm, t.length_mm, 1e-9);
  EXPECT_EQ(main_only.tags.size(), 3u);  // 1, 3 and 4

  const Track via_bypass = route_track(t, {"bypass"});
  EXPECT_NEAR(via_bypass.length_mm, bypass.from_s_mm + bypass.path.length_mm + (t.length_mm - bypass.to_s_mm), 1e-6);
  EXPECT_LT(norm(track_pose_at(via_bypass, via_bypass.length_mm).position - track_pose_at(t, t.length_mm).position),
            1.0);
  // Halfway along the bypass the route is beside the main line, not on it.
  const double mid = bypass.from_s_mm + bypass.path.length_mm / 2;
  EXPECT_GT(distance_to_centreline_mm(t, track_pose_at(via_bypass, mid).position), 80.0);
  bool has_tag_2 = false;
  for (const TrackTag& tag : via_bypass.tags) {
    if (tag.id == 2) {
      has_tag_2 = true;
      EXPECT_NEAR(tag.at_s_mm, bypass.from_s_mm + 580.0, 1e-9);
      EXPECT_LT(norm(track_pose_at(via_bypass, tag.at_s_mm).position - tag.position), 1e-6);
    }
  }
  EXPECT_TRUE(has_tag_2);

  const Track via_spur = route_track(t, {"spur"});
  EXPECT_NEAR(via_spur.length_mm, spur.from_s_mm + spur.path.length_mm, 1e-6);
  EXPECT_LT(norm(track_pose_at(via_spur, via_spur.length_mm).position -
                 track_pose_at(spur.path, spur.path.length_mm).position),
            1e-6);
  int ids = 0;
  for (const TrackTag& tag : via_spur.tags) ids += tag.id == 5 ? 1 : tag.id == 4 ? 100 : 0;
  EXPECT_EQ(ids, 1);  // the spur's end tag, not the main line's

  EXPECT_THROW(route_track(t, {"tunnel"}), InputError);
}

// The route's junction and branch regions: each taken branch is a region of its own
// length; each fork and merge the route passes (taken or not) is a junction region that
// starts a line width before the fork and ends where the branch lies apart, where a second
// strip no longer sits under the array.
TEST(TrackRoute, ARouteMarksItsForksMergesAndBranchesAsRegions) {
  const Track t = junctions();
  const TrackBranch& bypass = *find_branch(t, "bypass");
  const auto region = [](const Track& route, const std::string& name) -> const TrackRegion* {
    for (const TrackRegion& r : route.regions)
      if (r.name == name) return &r;
    return nullptr;
  };
  const Track via_bypass = route_track(t, {"bypass"});
  const TrackRegion* branch = region(via_bypass, "branch bypass");
  ASSERT_NE(branch, nullptr);
  EXPECT_EQ(branch->kind, RegionKind::branch);
  EXPECT_NEAR(branch->s_start_mm, bypass.from_s_mm, 1e-9);
  EXPECT_NEAR(branch->s_end_mm - branch->s_start_mm, bypass.path.length_mm, 1e-9);
  const TrackRegion* fork = region(via_bypass, "fork bypass");
  const TrackRegion* merge = region(via_bypass, "merge bypass");
  ASSERT_NE(fork, nullptr);
  ASSERT_NE(merge, nullptr);
  EXPECT_EQ(fork->kind, RegionKind::junction);
  EXPECT_NEAR(fork->s_start_mm, bypass.from_s_mm - t.line_width_mm, 1e-9);
  // Where the fork region ends the route is apart from the main line; a little before, not.
  const double apart = kApartLineWidths * t.line_width_mm;
  EXPECT_GE(distance_to_centreline_mm(t, track_pose_at(via_bypass, fork->s_end_mm).position), apart - 1e-6);
  EXPECT_LT(distance_to_centreline_mm(t, track_pose_at(via_bypass, fork->s_end_mm - 4.0).position), apart);
  EXPECT_GE(distance_to_centreline_mm(t, track_pose_at(via_bypass, merge->s_start_mm).position), apart - 1e-6);
  EXPECT_NEAR(merge->s_end_mm, branch->s_end_mm + t.line_width_mm, 1e-9);
  // The spur's fork is passed on the main line after the merge: a junction there too.
  EXPECT_NE(region(via_bypass, "fork spur"), nullptr);
  EXPECT_EQ(region(via_bypass, "branch spur"), nullptr);
  // On the main line only, both forks and the bypass's merge are passed; no branch regions.
  const Track main_only = route_track(t, {});
  for (const char* name : {"fork bypass", "merge bypass", "fork spur"})
    EXPECT_NE(region(main_only, name), nullptr) << name;
  for (const TrackRegion& r : main_only.regions) EXPECT_NE(r.kind, RegionKind::branch) << r.name;
  // Cut at a stop on the spur, the spur's branch region ends at the stop.
  const Track via_spur = route_track(t, {"spur"});
  const Track stopped = track_up_to(via_spur, via_spur.length_mm - 100.0);
  const TrackRegion* spur = region(stopped, "branch spur");
  ASSERT_NE(spur, nullptr);
  EXPECT_NEAR(spur->s_end_mm, via_spur.length_mm - 100.0, 1e-9);
}

// A merge that does not meet the main line, a tag on a branch that is not there, two tags
// with one id: refused, naming the JSON path.
TEST(TrackRoute, BadJunctionsAreRefusedWithTheirPath) {
  auto load = [](const nlohmann::json& doc) { return track_from_json(doc, "j.json"); };
  nlohmann::json base = {
      {"name", "j"}, {"start", {{"x_mm", 0}, {"y_mm", 0}}}, {"pieces", {{{"kind", "straight"}, {"length_mm", 1000}}}}};
  nlohmann::json miss = base;
  miss["branches"] = {{{"name", "b"},
                       {"from_s_mm", 100},
                       {"to_s_mm", 600},
                       {"pieces", {{{"kind", "arc"}, {"direction", "left"}, {"angle_deg", 20}, {"radius_mm", 300}}}}}};
  try {
    load(miss);
    ADD_FAILURE() << "a merge off the line loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/branches/0/to_s_mm"), std::string::npos) << e.what();
  }
  nlohmann::json tag = base;
  tag["tags"] = {{{"id", 1}, {"branch", "nowhere"}, {"at_s_mm", 10}}};
  EXPECT_THROW(load(tag), InputError);
  nlohmann::json twice = base;
  twice["tags"] = {{{"id", 7}, {"at_s_mm", 10}}, {{"id", 7}, {"at_s_mm", 20}}};
  try {
    load(twice);
    ADD_FAILURE() << "two tags with one id loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/tags/1/id"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace magnav
