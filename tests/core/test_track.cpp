#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/track.hpp"
#include "core/track_file.hpp"
#include "tests/support/test_support.hpp"

namespace magnav {
namespace {

Track paper_track() { return load_track_file(test::source_path("scenarios/tracks/paper.json")); }
Track figure_eight() { return load_track_file(test::source_path("scenarios/tracks/figure-eight.json")); }

constexpr double kR = 1136.0 / kPi;  // the paper's semicircle radius

TEST(Track, PaperLengthIs2742) { EXPECT_NEAR(paper_track().length_mm, 2742.0, 0.01); }

TEST(Track, PoseAtEachPieceBoundary) {
  Track t = paper_track();
  struct Expect {
    double s, x, y, heading_deg;
  };
  // Corners turn left: +x, then +y, then -x; the semicircle brings it back to +x.
  const Expect cases[] = {
      {0, 0, 0, 0},
      {404, 404, 0, 90},
      {976, 404, 572, 180},
      {1571, 404 - 595, 572, 180},
      {2707, 404 - 595, 572 - 2 * kR, 360},
      {2742, 404 - 595 + 35, 572 - 2 * kR, 360},
  };
  for (const Expect& e : cases) {
    Pose2 p = track_pose_at(t, e.s);
    EXPECT_NEAR(p.position.x_mm, e.x, 1e-6) << "s=" << e.s;
    EXPECT_NEAR(p.position.y_mm, e.y, 1e-6) << "s=" << e.s;
    EXPECT_NEAR(wrap_angle_rad(p.heading_rad - deg_to_rad(e.heading_deg)), 0.0, 1e-9) << "s=" << e.s;
  }
  // Just before a vertex the heading is still the incoming one.
  EXPECT_NEAR(track_pose_at(t, 403.999).heading_rad, 0.0, 1e-12);
}

TEST(Track, ArcPointsMatchClosedForm) {
  Track t = paper_track();
  const Vec2 centre{404 - 595, 572 - kR};
  for (double phi = 0; phi <= kPi; phi += kPi / 16) {
    Pose2 p = track_pose_at(t, 1571 + kR * phi);
    // Heading -x at the start, turning left (counter-clockwise about the centre).
    EXPECT_NEAR(p.position.x_mm, centre.x_mm - kR * std::sin(phi), 1e-6);
    EXPECT_NEAR(p.position.y_mm, centre.y_mm + kR * std::cos(phi), 1e-6);
    EXPECT_NEAR(norm(p.position - centre), kR, 1e-6);
    EXPECT_NEAR(wrap_angle_rad(p.heading_rad - (kPi + phi)), 0.0, 1e-9);
  }
}

// For points off the interior of every piece, projection inverts pose + lateral * normal.
TEST(Track, ProjectionInvertsPoseAndNormal) {
  for (const Track& t : {paper_track(), figure_eight()}) {
    std::mt19937 rng(7);
    for (const TrackPiece& piece : t.pieces) {
      double len = piece.s_end_mm - piece.s_start_mm;
      if (len < 60) continue;
      std::uniform_real_distribution<double> ds(piece.s_start_mm + 25, piece.s_end_mm - 25);
      std::uniform_real_distribution<double> dl(-20, 20);
      for (int k = 0; k < 200; ++k) {
        double s = ds(rng), lat = dl(rng);
        Pose2 p = track_pose_at(t, s);
        Vec2 q = p.position + lat * left_normal(p.heading_rad);
        TrackProjection pr = project_to_track_near(t, q, s - 20, s + 20);
        EXPECT_NEAR(pr.s_mm, s, 1e-6) << t.name;
        EXPECT_NEAR(pr.lateral_mm, lat, 1e-6) << t.name;
        EXPECT_NEAR(pr.distance_mm, std::abs(lat), 1e-6);
        // The global projection reconstructs the point too, whichever piece it picks.
        TrackProjection g = project_to_track(t, q);
        Pose2 pg = track_pose_at(t, g.s_mm);
        Vec2 back = pg.position + g.lateral_mm * left_normal(pg.heading_rad);
        if (t.pieces[g.piece].kind != PieceKind::vertex) {
          EXPECT_NEAR(norm(back - q), 0.0, 1e-6);
        }
        EXPECT_LE(g.distance_mm, std::abs(lat) + 1e-9);
      }
    }
  }
}

// The projection's heading is the line's heading where it lands, as track_pose_at gives it
// (outside a corner, where the vertex is closest: the outgoing leg's), anywhere near the line.
TEST(Track, ProjectionHeadingIsTheLinesHeadingAtTheClosestPoint) {
  for (const Track& t : {paper_track(), figure_eight()}) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> ds(0.0, t.length_mm), dl(-40, 40);
    int vertices = 0;
    std::vector<double> corners;
    for (const TrackPiece& piece : t.pieces) {
      if (piece.kind == PieceKind::vertex) corners.push_back(piece.s_start_mm);
    }
    for (int k = 0; k < 4000; ++k) {
      // Every other point scattered round a corner (if the track has one), the rest beside the line.
      const bool round_corner = !corners.empty() && k % 2 == 0;
      const double s = round_corner ? corners[static_cast<std::size_t>(k / 2) % corners.size()] : ds(rng);
      const Pose2 p = track_pose_at(t, s);
      const Vec2 q =
          round_corner ? p.position + Vec2{dl(rng), dl(rng)} : p.position + dl(rng) * left_normal(p.heading_rad);
      const TrackProjection pr = project_to_track_near(t, q, s - 60, s + 60);
      const double expected = track_pose_at(t, track_s_in_lap(t, pr.s_mm)).heading_rad;
      EXPECT_NEAR(wrap_angle_rad(pr.heading_rad - expected), 0.0, 1e-9) << t.name << " s " << pr.s_mm;
      vertices += t.pieces[pr.piece].kind == PieceKind::vertex;
    }
    if (t.name == paper_track().name) {
      EXPECT_GT(vertices, 0) << "some points lie outside a corner";
    }
  }
}

// Anywhere in the plane, near or far, the projection's distance is the least distance to
// a dense polyline of the centreline (pieces that cannot be nearest are skipped early;
// that must never skip the nearest).
TEST(Track, ProjectionDistanceIsTheLeastDistanceToTheCentreline) {
  std::mt19937 rng(5);
  for (const Track& t : {paper_track(), figure_eight()}) {
    const std::vector<Vec2> line = track_polyline(t, 0.5);
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (Vec2 p : line)
      x0 = std::min(x0, p.x_mm), x1 = std::max(x1, p.x_mm), y0 = std::min(y0, p.y_mm), y1 = std::max(y1, p.y_mm);
    std::uniform_real_distribution<double> ux(x0 - 300, x1 + 300), uy(y0 - 300, y1 + 300);
    for (int i = 0; i < 400; ++i) {
      const Vec2 q{ux(rng), uy(rng)};
      double least = 1e18;
      for (std::size_t k = 1; k < line.size(); ++k) {
        const Vec2 a = line[k - 1], d = line[k] - a;
        const double u = std::clamp(dot(q - a, d) / dot(d, d), 0.0, 1.0);
        least = std::min(least, norm(q - (a + u * d)));
      }
      EXPECT_NEAR(project_to_track(t, q).distance_mm, least, 1e-3) << t.name << " at " << q.x_mm << ", " << q.y_mm;
    }
  }
}

// The distance from the last nearest piece is the distance: a sensor walking along and
// across the line (the hint carried, as the simulator carries it), and points anywhere
// with a hint from anywhere.
TEST(Track, TheDistanceFromALastNearestPieceIsTheDistance) {
  std::mt19937 rng(8);
  for (const Track& t : {paper_track(), figure_eight()}) {
    std::uniform_real_distribution<double> lateral(-60.0, 60.0), jump(-2000.0, 2000.0);
    std::uniform_int_distribution<int> piece(-1, static_cast<int>(t.pieces.size()));
    int hint = 0;
    for (double s = 0.0; s <= t.length_mm; s += 3.7) {
      const Pose2 at = track_pose_at(t, s);
      const Vec2 q = at.position + lateral(rng) * left_normal(at.heading_rad);
      EXPECT_NEAR(distance_to_centreline_mm(t, q, hint), distance_to_centreline_mm(t, q), 1e-9) << t.name << " s " << s;
      ASSERT_GE(hint, 0);
      ASSERT_LT(hint, static_cast<int>(t.pieces.size()));
      int any = piece(rng);  // out of range too: taken as piece 0
      const Vec2 far = q + Vec2{jump(rng), jump(rng)};
      EXPECT_NEAR(distance_to_centreline_mm(t, far, any), distance_to_centreline_mm(t, far), 1e-9) << t.name;
    }
  }
}

TEST(Track, OutsideAVertexTheCornerIsClosestAndTheSideIsRight) {
  Track t = paper_track();
  // Outside the first (left) corner is the robot's right: negative lateral.
  TrackProjection pr = project_to_track(t, {404 + 3, -4});
  EXPECT_NEAR(pr.s_mm, 404, 1e-9);
  EXPECT_NEAR(pr.lateral_mm, -5, 1e-9);
  // Straight ahead of the incoming leg, past the corner: outside, so right.
  pr = project_to_track(t, {404 + 4, 0});
  EXPECT_NEAR(pr.lateral_mm, -4, 1e-9);
  // Inside the corner, on the left: positive, to the nearer leg.
  pr = project_to_track(t, {400, 7});
  EXPECT_NEAR(pr.lateral_mm, 4, 1e-9);
  EXPECT_NEAR(pr.s_mm, 404 + 7, 1e-9);
}

TEST(Track, BeyondTheEndsTheEndPointIsClosest) {
  Track t = paper_track();
  TrackProjection pr = project_to_track(t, {-30, 2});
  EXPECT_NEAR(pr.s_mm, 0, 1e-9);
  EXPECT_NEAR(pr.lateral_mm, std::hypot(30, 2), 1e-9);
  Pose2 end = track_pose_at(t, t.length_mm);
  pr = project_to_track(t, end.position + Vec2{40, -3});
  EXPECT_NEAR(pr.s_mm, t.length_mm, 1e-9);
  EXPECT_NEAR(pr.lateral_mm, -std::hypot(40, 3), 1e-9);
}

// Walks a smooth path that cuts both paper corners (a 40 mm chord across each vertex,
// a 5 mm wobble elsewhere), tracking s with a window that only looks ahead.
TEST(Track, ProgressAwareProjectionStaysOnTheRightPieceThroughCorners) {
  Track t = paper_track();
  double s_prev = 0;
  int piece_prev = 0;
  int turned = 0;
  for (double s = 0; s <= t.length_mm; s += 2.0) {
    Pose2 p = track_pose_at(t, s);
    double lat = 5 * std::sin(s / 60.0);
    Vec2 q = p.position + lat * left_normal(p.heading_rad);
    // Near a vertex, pull the point onto a chord: the robot cuts the corner.
    for (double v : {404.0, 976.0}) {
      double d = std::abs(s - v);
      if (d < 20) {
        Pose2 a = track_pose_at(t, v - 20), b = track_pose_at(t, v + 20);
        double w = (s - (v - 20)) / 40;
        q = (1 - w) * a.position + w * b.position;
      }
    }
    TrackProjection pr = project_to_track_near(t, q, s_prev - 1, s_prev + 60);
    ASSERT_GE(pr.s_mm, s_prev - 1) << "s went back at true s=" << s;
    ASSERT_LE(pr.s_mm - s_prev, 45) << "jumped ahead at true s=" << s;
    ASSERT_GE(pr.piece, piece_prev) << "piece went back at s=" << s;
    ASSERT_LE(pr.distance_mm, 15) << "lost the track at s=" << s;
    if (pr.piece != piece_prev) ++turned;
    s_prev = std::max(s_prev, pr.s_mm);
    piece_prev = pr.piece;
  }
  EXPECT_NEAR(s_prev, t.length_mm, 2.0);
  EXPECT_GE(turned, 4);
}

TEST(Track, ProgressAwareProjectionHoldsThroughAFigureEightCrossing) {
  Track t = figure_eight();
  const double s_cross = 300 + 1.5 * kPi * 300 + 300;  // middle of the crossing straight
  // 3 mm left of the second pass: exactly on the first pass's centreline.
  Pose2 p = track_pose_at(t, s_cross);
  Vec2 q = p.position + 3.0 * left_normal(p.heading_rad);
  TrackProjection global = project_to_track(t, q);
  EXPECT_GT(std::abs(global.s_mm - s_cross), 1000) << "the global projection should snap to another pass";
  TrackProjection near = project_to_track_near(t, q, s_cross - 30, s_cross + 30);
  EXPECT_NEAR(near.s_mm, s_cross, 1e-6);
  EXPECT_NEAR(near.lateral_mm, 3.0, 1e-6);

  // And a full lap with a wobble keeps s within a millimetre of the truth everywhere.
  double s_prev = 0;
  for (double s = 0; s <= t.length_mm; s += 5.0) {
    Pose2 ps = track_pose_at(t, s);
    double lat = 4 * std::sin(s / 40.0);
    Vec2 qs = ps.position + lat * left_normal(ps.heading_rad);
    TrackProjection pr = project_to_track_near(t, qs, s_prev - 1, s_prev + 30);
    ASSERT_NEAR(pr.s_mm, s, 1e-6) << "at s=" << s;
    ASSERT_NEAR(pr.lateral_mm, lat, 1e-6) << "at s=" << s;
    s_prev = pr.s_mm;
  }
}

TEST(Track, WindowEdgeIsFlagged) {
  Track t = paper_track();
  TrackProjection pr = project_to_track_near(t, {200, 1}, 0, 100);
  EXPECT_TRUE(pr.at_window_edge);
  EXPECT_NEAR(pr.s_mm, 100, 1e-9);
  pr = project_to_track_near(t, {50, 1}, 0, 100);
  EXPECT_FALSE(pr.at_window_edge);
}

TEST(Track, PolylineFollowsTheCentreline) {
  Track t = paper_track();
  auto pts = track_polyline(t, 5.0);
  ASSERT_GT(pts.size(), 200u);
  double len = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    double step = norm(pts[i] - pts[i - 1]);
    EXPECT_LE(step, 5.0 + 1e-9);
    len += step;
    EXPECT_LT(distance_to_centreline_mm(t, pts[i]), 1e-6);
  }
  // Chords are a little shorter than the arc; straights are exact.
  EXPECT_NEAR(len, t.length_mm, 0.1);
  EXPECT_LT(len, t.length_mm);
}

TEST(Track, IlluminanceRisesInsideTheLightZone) {
  Track t = paper_track();
  Vec2 vertex2 = track_pose_at(t, 976).position;
  EXPECT_DOUBLE_EQ(illuminance_lux(t, vertex2), 12000);
  EXPECT_DOUBLE_EQ(illuminance_lux(t, {0, 0}), 500);
  // The soft edge is centred on the radius and monotone across it.
  EXPECT_NEAR(illuminance_lux(t, vertex2 + Vec2{0, -187}), (12000 + 500) / 2.0, 1e-6);
  double prev = 1e9;
  for (double r = 150; r <= 220; r += 1) {
    double lux = illuminance_lux(t, vertex2 + Vec2{0, -r});
    EXPECT_LE(lux, prev + 1e-9);
    prev = lux;
  }
}

}  // namespace
}  // namespace magnav
