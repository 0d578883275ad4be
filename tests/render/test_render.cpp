#include <cmath>
#include <filesystem>
#include <regex>
#include <set>
#include <stack>

#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/track_file.hpp"
#include "render/canvas.hpp"
#include "render/filmstrip.hpp"
#include "render/label_layout.hpp"
#include "render/playback.hpp"
#include "render/plot.hpp"
#include "render/run_frames.hpp"
#include "render/scene.hpp"
#include "render/video.hpp"
#include "tests/support/test_support.hpp"
#include "tests/support/video_frames.hpp"

namespace magnav::render {
namespace {

Track paper() { return load_track_file(test::source_path("scenarios/tracks/paper.json")); }

OffscreenGl& gl() {
  static auto ctx = OffscreenGl::create(640, 480);
  return *ctx;
}

double blueness(const cv::Mat& img, cv::Point2f p) {
  const cv::Vec3b c = img.at<cv::Vec3b>(static_cast<int>(p.y), static_cast<int>(p.x));
  return c[0] - 0.5 * (c[1] + c[2]);
}

TEST(Render, ContextIsCoreProfile33OrNewer) {
  EXPECT_FALSE(gl().provider().empty());
  if (const char* only = std::getenv("MAGNAV_GL_PROVIDER")) {
    EXPECT_EQ(gl().provider(), std::string(only) == "egl" ? "EGL surfaceless" : "OSMesa");
  }
  EXPECT_NE(gl().version().find("Core"), std::string::npos) << gl().version();
}

TEST(Render, TheRobotIsWhereTheCameraProjectionSaysAndFramesAreNeverBlank) {
  Track t = paper();
  SceneRenderer scene(gl(), t, true);
  RobotLook look;
  for (double heading : {0.0, 1.0, 2.5}) {
    RobotPose pose{200, 100, heading, 0.0, 0, 0};
    Camera cam = top_camera_at({200, 100}, 600, gl().width(), gl().height());
    cv::Mat img = scene.render(cam, pose, look, {});
    ASSERT_EQ(img.cols, 640);
    ASSERT_EQ(img.rows, 480);
    cv::Scalar mean, sd;
    cv::meanStdDev(img, mean, sd);
    EXPECT_GT(sd[0] + sd[1] + sd[2], 10.0) << "blank frame";
    // The battery's top centre, projected: it must be battery blue there ...
    const Eigen::Vector3f top_of_battery(200, 100, static_cast<float>(look.wheel_radius_mm) + 142);
    const cv::Point2f p = cam.project(top_of_battery, img.cols, img.rows);
    EXPECT_GT(blueness(img, p), 60) << "heading " << heading;
    // ... and the floor well away from the robot is not.
    EXPECT_LT(blueness(img, cam.project({200 + 250, 100 + 180, 0}, img.cols, img.rows)), 20);
  }
}

// One sample skips the multisample buffer and its resolve: the same scene, with the
// edges stair-stepped (fewer in-between colours) instead of blended.
TEST(Render, SingleSampleDrawsTheSameSceneWithoutBlendedEdges) {
  Track t = paper();
  RobotPose pose{200, 100, 0.7, 0.05, 0, 0};
  const Camera cam = chase_camera(pose, 320, 240);
  // Both contexts alive at once: each render makes its own current.
  auto one = OffscreenGl::create(320, 240, 1);
  auto four = OffscreenGl::create(320, 240, 4);
  SceneRenderer scene_one(*one, t, true), scene_four(*four, t, true);
  const cv::Mat a = scene_one.render(cam, pose, {}, {}).clone();
  const cv::Mat b = scene_four.render(cam, pose, {}, {}).clone();
  const cv::Mat again = scene_one.render(cam, pose, {}, {});
  EXPECT_EQ(cv::norm(a, again, cv::NORM_INF), 0.0) << "a context switch changed the picture";
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar mean_diff = cv::mean(diff);
  EXPECT_LT(mean_diff[0] + mean_diff[1] + mean_diff[2], 6.0) << "the two pictures differ beyond their edges";
  const auto colours = [](const cv::Mat& img) {
    std::set<uint32_t> c;
    for (int y = 0; y < img.rows; ++y) {
      for (int x = 0; x < img.cols; ++x) {
        const cv::Vec3b v = img.at<cv::Vec3b>(y, x);
        c.insert(static_cast<uint32_t>(v[0]) << 16 | static_cast<uint32_t>(v[1]) << 8 | v[2]);
      }
    }
    return c.size();
  };
  EXPECT_GT(colours(b), colours(a) + 50) << "4x MSAA should blend edge pixels";
}

TEST(Render, TheTrajectoryOverlayLiesOnTheProjectedPath) {
  Track t = paper();
  SceneRenderer scene(gl(), t, false);
  std::vector<Vec2> path;
  for (double x = -50; x <= 250; x += 2) path.push_back({x, 60 + 30 * std::sin(x / 40)});
  Camera cam = top_camera_at({100, 60}, 500, gl().width(), gl().height());
  RobotPose pose{400, 300, 0, 0, 0, 0};  // out of the way
  cv::Mat img = scene.render(cam, pose, RobotLook{}, path);
  int red = 0;
  for (std::size_t i = 0; i < path.size(); i += 10) {
    const cv::Point2f p =
        cam.project({static_cast<float>(path[i].x_mm), static_cast<float>(path[i].y_mm), 2.5f}, img.cols, img.rows);
    const cv::Vec3b c = img.at<cv::Vec3b>(static_cast<int>(p.y), static_cast<int>(p.x));
    red += c[2] > 150 && c[1] < 90 && c[0] < 90;
  }
  EXPECT_GE(red, 14);  // all 16 samples but for anti-aliasing at most two
}

// The chase view looks down past the robot: the floor 200-450 mm ahead is in the frame
// and above the top of the robot's body (the battery's top front edge, 184 mm up, 70 mm
// ahead of the axle), so the body hides none of it; the robot itself is in the frame.
TEST(Render, TheChaseViewShowsTheTrackAheadOverTheRobot) {
  for (double heading : {0.0, 1.0, -2.5}) {
    RobotPose pose;
    pose.x_mm = 300, pose.y_mm = -200, pose.heading_rad = heading;
    const Camera cam = chase_camera(pose, 960, 540);
    const Eigen::Vector3f ahead_dir{static_cast<float>(std::cos(heading)), static_cast<float>(std::sin(heading)), 0.0f};
    const Eigen::Vector3f axle{300.0f, -200.0f, 0.0f};
    const cv::Point2f body_top = cam.project(axle + 70.0f * ahead_dir + Eigen::Vector3f{0, 0, 184}, 960, 540);
    EXPECT_GT(body_top.y, 0.0f);
    EXPECT_LT(body_top.y, 540.0f);
    for (float d : {200.0f, 300.0f, 400.0f, 450.0f}) {
      const cv::Point2f q = cam.project(axle + d * ahead_dir, 960, 540);
      EXPECT_GT(q.x, 0.0f) << d;
      EXPECT_LT(q.x, 960.0f) << d;
      EXPECT_GT(q.y, 0.0f) << d;
      EXPECT_LT(q.y, body_top.y) << d << " mm ahead is hidden behind the body";
    }
  }
}

// A track with junctions: the floor shows every branch's strip, and the overview frames it.
TEST(Render, TheFloorShowsEveryBranchOfATrackWithJunctions) {
  Track t = build_track("j", {{0, 0}, 0}, {{PieceKind::straight, 1000, 0}});
  TrackBranch b;
  b.name = "spur";
  b.from_s_mm = 200;
  b.path = build_track("spur", {{200, 0}, 0}, {{PieceKind::arc, 400 * 0.5236, -0.5236}, {PieceKind::straight, 300, 0}});
  t.branches.push_back(b);
  auto ctx = OffscreenGl::create(400, 300, 1);
  SceneRenderer scene(*ctx, t, true);
  const Camera cam = top_camera(t, 400, 300, 40);
  const Vec2 end = track_pose_at(b.path, b.path.length_mm - 20).position;
  const cv::Point2f px = cam.project({static_cast<float>(end.x_mm), static_cast<float>(end.y_mm), 0.0f}, 400, 300);
  ASSERT_TRUE(px.x > 0 && px.x < 400 && px.y > 0 && px.y < 300) << "the branch is outside the overview";
  RobotPose far_away;
  far_away.x_mm = 900;
  const cv::Mat img = scene.render(cam, far_away, RobotLook{}, {});
  const cv::Vec3b c = img.at<cv::Vec3b>(static_cast<int>(px.y), static_cast<int>(px.x));
  // The strip's colour (reddish brown), not the floor's beige.
  EXPECT_GT(c[2], c[1] + 40) << int(c[0]) << " " << int(c[1]) << " " << int(c[2]);
}

TEST(Plot, DataLandsOnThePixelsTheAxesPredict) {
  auto font = Font::load_default();
  RasterCanvas c(800, 600, font);
  Plot p(c, {100, 50, 600, 400}, PlotStyle::for_width(800));
  p.set_limits(0, 10, -5, 5);
  EXPECT_DOUBLE_EQ(p.px(0), 100);
  EXPECT_DOUBLE_EQ(p.px(10), 700);
  EXPECT_DOUBLE_EQ(p.py(-5), 450);
  EXPECT_DOUBLE_EQ(p.py(5), 50);
  p.line({2, 8}, {1, 1}, palette::red);
  p.finish();
  const cv::Vec3b on = c.mat().at<cv::Vec3b>(static_cast<int>(p.py(1)), static_cast<int>(p.px(5)));
  EXPECT_GT(on[2], 180);
  EXPECT_LT(on[1], 100);
  const cv::Vec3b off = c.mat().at<cv::Vec3b>(static_cast<int>(p.py(3)), static_cast<int>(p.px(5)));
  EXPECT_GT(off[1], 200);  // still white
  const auto ticks = Plot::nice_ticks(0, 2742, 5);
  EXPECT_DOUBLE_EQ(ticks.front(), 0);
  EXPECT_DOUBLE_EQ(ticks[1], 500);
  EXPECT_EQ(format_tick(-2.0, 1.0), "\u22122");
}

// Layers, not call order: a curve lying on a grid value is drawn over the grid line, also
// when the axes are asked for after it, and the shading is under both.
TEST(Plot, TheGridAndShadingLieUnderTheDataWhateverTheOrderOfTheCalls) {
  auto font = Font::load_default();
  RasterCanvas c(800, 600, font);
  Plot p(c, {100, 50, 600, 400}, PlotStyle::for_width(800));
  p.set_limits(0, 10, -5, 5);
  p.line({1, 9}, {0, 0}, palette::red);  // on the y = 0 grid line
  p.axes("x", "y");
  p.shade_x(4, 6, palette::blue, 0.5);
  p.finish();
  const cv::Vec3b on = c.mat().at<cv::Vec3b>(static_cast<int>(std::lround(p.py(0))), static_cast<int>(p.px(5)));
  EXPECT_GT(on[2], 190);  // red, not the grid's grey nor the shading's blue
  EXPECT_LT(on[1], 80);
  EXPECT_LT(on[0], 80);
  const cv::Vec3b shaded = c.mat().at<cv::Vec3b>(static_cast<int>(p.py(3)), static_cast<int>(p.px(5)));
  EXPECT_GT(shaded[0], shaded[2] + 40);  // blue-ish where there is only shading
}

TEST(LabelLayout, ASegmentCrossesABoxOnlyWhereItPassesThroughIt) {
  const LabelBox b{10, 10, 20, 20};
  EXPECT_TRUE(segment_crosses_box({0, 15}, {30, 15}, b));   // straight through
  EXPECT_TRUE(segment_crosses_box({15, 15}, {16, 16}, b));  // inside
  EXPECT_TRUE(segment_crosses_box({5, 5}, {25, 25}, b));    // the diagonal
  EXPECT_FALSE(segment_crosses_box({0, 0}, {30, 5}, b));    // above it
  EXPECT_FALSE(segment_crosses_box({0, 25}, {25, 40}, b));  // past a corner
  EXPECT_FALSE(segment_crosses_box({0, 15}, {9, 15}, b));   // stops short
}

TEST(LabelLayout, TheFirstClearCandidateIsTakenAndAClaimedPlaceIsNotGivenTwice) {
  LabelLayout layout({0, 0, 100, 100}, 1.0);
  layout.add_line({{0, 50}, {100, 50}});
  bool clear = false;
  // The first candidate sits on the line, the second is clear.
  EXPECT_EQ(layout.place({{10, 45, 40, 55}, {10, 20, 40, 30}}, clear), 1u);
  EXPECT_TRUE(clear);
  // The same place again is taken now: the next clear one.
  EXPECT_EQ(layout.place({{10, 20, 40, 30}, {60, 20, 90, 30}}, clear), 1u);
  EXPECT_TRUE(clear);
  // Nothing clear: the least bad (one past the frame's edge, not on the line and a taken
  // place), reported.
  EXPECT_EQ(layout.place({{10, 25, 40, 55}, {95, 70, 120, 80}}, clear), 1u);
  EXPECT_FALSE(clear);
}

// Text that would leave the canvas is noted, on either back-end, whichever edge and
// however it is aligned or turned; moved inside by anchor_inside it is whole, and one too
// wide for the canvas fits at the size size_to_fit gives.
TEST(Canvas, AMarkLeavingTheCanvasIsNoted) {
  auto font = Font::load_default();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    // A triangle and a line somewhere on an 800 x 600 canvas, then the same pushed past a
    // random edge by 5-100 px.
    std::vector<cv::Point2d> pts;
    for (int k = 0; k < 3; ++k) pts.emplace_back(50 + 700 * u(rng), 50 + 500 * u(rng));
    RasterCanvas ok(800, 600, font);
    SvgCanvas ok_svg(800, 600, font);
    for (Canvas* c : std::initializer_list<Canvas*>{&ok, &ok_svg}) {
      c->fill_polygon(pts, palette::black);
      c->polyline(pts, palette::black, 2);
      EXPECT_TRUE(c->layout_issues().empty());
    }
    const int edge = trial % 4;
    const double push = 5 + 95 * u(rng);
    std::vector<cv::Point2d> out = pts;
    cv::Point2d& q = out[static_cast<std::size_t>(trial) % 3];
    q = edge == 0   ? cv::Point2d(-push, q.y)
        : edge == 1 ? cv::Point2d(800 + push, q.y)
        : edge == 2 ? cv::Point2d(q.x, -push)
                    : cv::Point2d(q.x, 600 + push);
    RasterCanvas shape(800, 600, font), line(800, 600, font);
    shape.fill_polygon(out, palette::black);
    line.polyline(out, palette::black, 2);
    ASSERT_EQ(shape.layout_issues().size(), 1u);
    EXPECT_NE(shape.layout_issues()[0].find("a shape leaves the canvas"), std::string::npos);
    ASSERT_EQ(line.layout_issues().size(), 1u);
    EXPECT_NE(line.layout_issues()[0].find("a line leaves the canvas"), std::string::npos);
  }
}

// Texts whose boxes cross are counted, whoever drew them: at random places, a pair is
// counted exactly when the test's own boxes (width by 0.76 of the size up, 0.24 down)
// overlap by more than a pixel either way.
TEST(Canvas, OverlappingTextsAreCountedPairByPair) {
  auto font = Font::load_default();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 40; ++trial) {
    RasterCanvas c(800, 600, font);
    struct Box {
      double x0, x1, y0, y1;
    };
    std::vector<Box> boxes;
    const std::string words[] = {"curve 5", "straight 10", "3406.3", "corner 5", "lap 0"};
    for (int k = 0; k < 4; ++k) {
      const std::string& w = words[static_cast<std::size_t>(k + trial) % 5];
      const cv::Point2d at{50 + 550 * u(rng), 40 + 120 * u(rng)};
      c.text(at, w, 26, palette::black, Align::left);
      boxes.push_back({at.x, at.x + c.text_width(w, 26), at.y - 0.76 * 26, at.y + 0.24 * 26});
    }
    std::size_t expected = 0;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      for (std::size_t j = i + 1; j < boxes.size(); ++j) {
        const double dx = std::min(boxes[i].x1, boxes[j].x1) - std::max(boxes[i].x0, boxes[j].x0);
        const double dy = std::min(boxes[i].y1, boxes[j].y1) - std::max(boxes[i].y0, boxes[j].y0);
        expected += dx > 1.0 && dy > 1.0 ? 1 : 0;
      }
    }
    EXPECT_EQ(c.overlapping_texts().size(), expected) << "trial " << trial;
  }
  RasterCanvas apart(800, 600, font);
  apart.text({100, 100}, "curve 5", 26, palette::black, Align::center);
  apart.text({100, 100 + 26 * 1.15}, "straight 6", 26, palette::black, Align::center);  // the next row
  EXPECT_TRUE(apart.overlapping_texts().empty());
  apart.text({110, 100}, "3617.5", 26, palette::black, Align::left);
  ASSERT_EQ(apart.overlapping_texts().size(), 1u);
  EXPECT_EQ(apart.overlapping_texts()[0], "text \"curve 5\" overlaps \"3617.5\"");
}

TEST(Canvas, TextLeavingTheCanvasIsNotedAndCanBeKeptInside) {
  auto font = Font::load_default();
  const std::string label = "lateral error (mm)";
  struct Case {
    cv::Point2d at;
    Align align;
    bool vertical;
  };
  const Case off[] = {{{2, 300}, Align::center, false}, {{795, 300}, Align::left, false},
                      {{400, 5}, Align::left, false},   {{400, 599}, Align::right, false},
                      {{3, 300}, Align::center, true},  {{400, 20}, Align::left, true}};
  for (const Case& k : off) {
    RasterCanvas raster(800, 600, font);
    SvgCanvas svg(800, 600, font);
    for (Canvas* c : std::initializer_list<Canvas*>{&raster, &svg}) {
      c->text(k.at, label, 30, palette::black, k.align, k.vertical);
      ASSERT_EQ(c->layout_issues().size(), 1u) << k.at.x << "," << k.at.y;
      EXPECT_NE(c->layout_issues()[0].find("leaves the canvas"), std::string::npos);
    }
    RasterCanvas kept(800, 600, font);
    kept.text(kept.anchor_inside(k.at, label, 30, k.align, k.vertical), label, 30, palette::black, k.align, k.vertical);
    EXPECT_TRUE(kept.layout_issues().empty()) << k.at.x << "," << k.at.y;
  }
  RasterCanvas inside(800, 600, font);
  inside.text({400, 300}, label, 30, palette::black, Align::center);
  EXPECT_TRUE(inside.layout_issues().empty());
  const std::string wide(80, 'W');
  const double size = inside.size_to_fit(wide, 30, 780);
  EXPECT_LT(size, 30.0);
  EXPECT_LE(inside.text_width(wide, size), 780.0);
  EXPECT_EQ(inside.size_to_fit(label, 30, 780), 30.0) << "a label that fits keeps its size";
}

// A marker's label whose first place would cross a curve moves clear of it; a label with
// nowhere clear to go is noted on the canvas.
TEST(Plot, LabelsKeepOffTheDataOrAreReported) {
  auto font = Font::load_default();
  RasterCanvas c(800, 600, font);
  {
    Plot p(c, {100, 50, 600, 400}, PlotStyle::for_width(800));
    p.set_limits(0, 10, -5, 5);
    p.line({0, 10}, {0.3, 0.3}, palette::blue);  // just above the marker: where its label goes first
    p.marker(5, 0, palette::red, "overshoot 9.3 mm");
  }
  EXPECT_TRUE(c.layout_issues().empty());
  RasterCanvas crowded(800, 600, font);
  {
    Plot p(crowded, {100, 50, 600, 400}, PlotStyle::for_width(800));
    p.set_limits(0, 10, -5, 5);
    for (double y = -5; y <= 5; y += 0.25) p.line({0, 10}, {y, y}, palette::blue);
    p.marker(5, 0, palette::red, "nowhere to go");
  }
  ASSERT_EQ(crowded.layout_issues().size(), 1u);
  EXPECT_NE(crowded.layout_issues()[0].find("nowhere to go"), std::string::npos);
}

// Minimal well-formedness: every tag closes in order, attributes are quoted.
bool well_formed_xml(const std::string& s) {
  std::stack<std::string> open;
  std::regex tag(R"(<(/?)([A-Za-z][\w:-]*)((?:\s+[\w:-]+="[^"]*")*)\s*(/?)>)");
  std::size_t pos = s.find("<svg");
  if (pos == std::string::npos) return false;
  for (std::sregex_iterator it(s.begin() + static_cast<long>(pos), s.end(), tag), end; it != end; ++it) {
    const auto& m = *it;
    if (m[4] == "/") continue;
    if (m[1] == "/") {
      if (open.empty() || open.top() != m[2]) return false;
      open.pop();
    } else {
      open.push(m[2]);
    }
  }
  return open.empty();
}

TEST(Plot, SvgIsXmlWithOnePathPerSeries) {
  auto font = Font::load_default();
  SvgCanvas svg(800, 600, font);
  Plot p(svg, {100, 50, 600, 400}, PlotStyle::for_width(800));
  p.set_limits(0, 10, -5, 5);
  const std::size_t before = [&] {
    std::string s = svg.str();
    std::size_t n = 0;
    for (std::size_t i = 0; (i = s.find("<path", i)) != std::string::npos; ++i) ++n;
    return n;
  }();
  p.line({0, 5, 10}, {0, 1, 0}, palette::blue, "a");
  p.line({0, 5, 10}, {1, 2, 1}, palette::red, "b");
  p.line({0, NAN, 10}, {1, 2, 1}, palette::red);  // a gap: no segment, no path
  p.finish();
  const std::string s = svg.str();
  std::size_t after = 0;
  for (std::size_t i = 0; (i = s.find("<path", i)) != std::string::npos; ++i) ++after;
  EXPECT_EQ(after - before, 2u);
  p.axes("x & y", "<label>");  // after finish(): records nothing
  EXPECT_EQ(svg.str(), s);
  SvgCanvas svg2(800, 600, font);
  Plot p2(svg2, {100, 50, 600, 400}, PlotStyle::for_width(800));
  p2.set_limits(0, 10, -5, 5);
  p2.axes("x & y", "<label>");
  p2.finish();
  EXPECT_TRUE(well_formed_xml(svg2.str()));
  EXPECT_NE(svg2.str().find("x &amp; y"), std::string::npos);
  EXPECT_FALSE(well_formed_xml("<svg><g></svg>"));
}

// A run as plain data: the robot driving the paper track's first straight at 140 mm/s,
// sampled every 5 ms, as a log or the simulator would give it.
RunPlayback straight_run(double seconds) {
  RunPlayback r;
  r.name = "straight";
  r.track = paper();
  for (double t = 0; t <= seconds + 1e-9; t += 0.005) {
    const double x = 140.0 * t;
    r.t_s.push_back(t);
    r.poses.push_back({x, 0.0, 0.0, 0.01, x / 42.0, x / 42.0});
    r.sensor_mm.push_back({x + 80.0, 0.0});
    r.s_mm.push_back(x + 80.0);
    r.error_mm.push_back(0.0);
  }
  return r;
}

TEST(Video, AShortVideoHasExactlyTheFramesAndSizeAskedFor) {
  const RunPlayback r = straight_run(1.2);
  test::TempDir dir;
  auto ctx = OffscreenGl::create(320, 240);
  VideoOptions o;
  o.width = 320, o.height = 240, o.fps = 10, o.max_seconds = 1.0;
  VideoResult v = write_run_video(*ctx, r, dir.file("v.mp4"), o, {});
  EXPECT_EQ(v.frames, 11);
  ASSERT_TRUE(std::filesystem::exists(v.path)) << v.path;
  const int n = test::count_video_frames(v.path, 320, 240);
  EXPECT_EQ(n, 11);
  // No temporary file left beside it.
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

// A refused run leaves nothing behind: the check comes before the file is opened.
// Two runs side by side on one clock: as long as the longer; the shorter held on its last
// frame under its banner (red across its middle) once it has ended, while the other moves.
TEST(Video, AComparisonRunsAsLongAsTheLongerRunAndHoldsTheShorterUnderItsBanner) {
  const RunPlayback longer = straight_run(1.2), shorter = straight_run(0.5);
  test::TempDir dir;
  auto ctx = OffscreenGl::create(160, 120);
  VideoOptions o;
  o.width = 320, o.height = 120, o.fps = 10;
  const VideoResult v =
      write_comparison_video(*ctx, {{&shorter, "track lost"}, {&longer, ""}}, dir.file("c.mp4"), o, {});
  const int want = static_cast<int>(std::floor(longer.t_s.back() * o.fps)) + 1;  // the longer run's, at 10 frames/s
  EXPECT_EQ(v.frames, want);
  cv::VideoCapture cap(v.path, cv::CAP_FFMPEG);
  std::vector<cv::Mat> frames;
  for (cv::Mat m; cap.read(m);) frames.push_back(m.clone());
  ASSERT_EQ(static_cast<int>(frames.size()), want);
  const std::size_t last = frames.size() - 1;
  ASSERT_EQ(frames[0].cols, 320);
  const auto half = [](const cv::Mat& m, int k) { return m(cv::Rect(k * 160, 0, 160, 120)); };
  const auto change = [&](int k, std::size_t a, std::size_t b) {
    return cv::norm(half(frames[a], k), half(frames[b], k), cv::NORM_L1) / (160.0 * 120 * 3);
  };
  EXPECT_LT(change(0, 8, last), 2.0);                             // held (up to the codec's noise)
  EXPECT_GT(change(1, 8, last), 2.0 * change(0, 8, last) + 0.5);  // still driving
  const cv::Vec3b banner = half(frames[last], 0).at<cv::Vec3b>(60, 10);
  EXPECT_GT(banner[2], 150);
  EXPECT_LT(banner[1], 110);
  // A context of the wrong size is refused before any file is made.
  auto wrong = OffscreenGl::create(320, 120);
  EXPECT_THROW(write_comparison_video(*wrong, {{&shorter, ""}, {&longer, ""}}, dir.file("d.mp4"), o, {}),
               std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir.file("d.mp4")));
}

// The runs' own videos and their comparison from one pass: each run's video has the frames
// write_run_video gives it, the comparison as many as the longer run, and a panel is the
// centre of its run's frame (below the HUDs, up to the codec's noise).
TEST(Video, RunVideosAndTheirComparisonShareOneRenderPerFrame) {
  const RunPlayback longer = straight_run(1.2), shorter = straight_run(0.5);
  test::TempDir dir;
  auto ctx = OffscreenGl::create(320, 240);
  VideoOptions o;
  o.width = 320, o.height = 240, o.fps = 10;
  const VideoSetResult set =
      write_run_videos_and_comparison(*ctx, {{&shorter, "track lost"}, {&longer, ""}},
                                      {dir.file("s.mp4"), dir.file("l.mp4")}, dir.file("c.mp4"), o, {});
  ASSERT_EQ(set.runs.size(), 2u);
  const VideoResult alone = write_run_video(*ctx, shorter, dir.file("alone.mp4"), o, {});
  EXPECT_EQ(set.runs[0].frames, alone.frames);
  EXPECT_EQ(test::count_video_frames(set.runs[0].path, 320, 240), alone.frames);
  EXPECT_EQ(set.comparison.frames, set.runs[1].frames);
  EXPECT_GT(set.runs[1].frames, set.runs[0].frames);
  cv::VideoCapture run(set.runs[1].path, cv::CAP_FFMPEG), cmp(set.comparison.path, cv::CAP_FFMPEG);
  cv::Mat a, b;
  for (int f = 0; f < 6; ++f) ASSERT_TRUE(run.read(a) && cmp.read(b));
  const cv::Rect below_huds(0, 170, 160, 60);
  const double diff =
      cv::norm(a(cv::Rect(80, 0, 160, 240))(below_huds), b(cv::Rect(160, 0, 160, 240))(below_huds), cv::NORM_L1) /
      (160.0 * 60 * 3);
  EXPECT_LT(diff, 4.0);
  // Panels cut from run frames need a perspective that crops: other views are refused, no file made.
  o.view = VideoView::overview;
  EXPECT_THROW(write_run_videos_and_comparison(*ctx, {{&shorter, ""}, {&longer, ""}},
                                               {dir.file("x1.mp4"), dir.file("x2.mp4")}, dir.file("x.mp4"), o, {}),
               std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.mp4")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("x1.mp4")));
}

TEST(Video, ViewsByNameAndAScaledPitchReachTheFrames) {
  VideoView view = VideoView::chase;
  EXPECT_TRUE(parse_video_view("follow", view));
  EXPECT_EQ(view, VideoView::follow);
  EXPECT_TRUE(parse_video_view("top", view));
  EXPECT_EQ(view, VideoView::overview);
  EXPECT_FALSE(parse_video_view("side", view));
  // The same run with its 0.01 rad of pitch drawn 1x and 25x: the body (and the HUD's
  // statement of the scale) differ; the follow view keeps the robot under the camera.
  const RunPlayback r = straight_run(0.3);
  test::TempDir dir;
  auto ctx = OffscreenGl::create(160, 120);
  VideoOptions o;
  o.width = 160, o.height = 120, o.fps = 10;
  std::vector<cv::Mat> first;
  for (double scale : {1.0, 25.0}) {
    o.pitch_scale = scale;
    const VideoResult v = write_run_video(*ctx, r, dir.file(scale == 1.0 ? "a.mp4" : "b.mp4"), o, {});
    cv::VideoCapture cap(v.path, cv::CAP_FFMPEG);
    cv::Mat m;
    ASSERT_TRUE(cap.read(m));
    first.push_back(m.clone());
  }
  EXPECT_GT(cv::norm(first[0], first[1], cv::NORM_L1) / (160.0 * 120 * 3), 1.0);
  const Camera follow = top_camera_at({r.poses[0].x_mm, r.poses[0].y_mm}, 900.0, 160, 120);
  const cv::Point2f at =
      follow.project({static_cast<float>(r.poses[0].x_mm), static_cast<float>(r.poses[0].y_mm), 0.0f}, 160, 120);
  EXPECT_NEAR(at.x, 80.0f, 1.0f);
  EXPECT_NEAR(at.y, 60.0f, 1.0f);
}

TEST(Video, ARunWithoutPosesIsRefusedAndLeavesNoFile) {
  RunPlayback r = straight_run(0.5);
  r.poses.clear();
  test::TempDir dir;
  auto ctx = OffscreenGl::create(128, 96);
  VideoOptions o;
  o.width = 128, o.height = 96, o.fps = 10;
  EXPECT_THROW(write_run_video(*ctx, r, dir.file("v.mp4"), o, {}), std::runtime_error);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(Filmstrip, FramesAreTakenAtTheSamplesNearestTheAskedArcLengths) {
  const RunPlayback r = straight_run(2.0);
  const auto frames = render_filmstrip(gl(), r, {100, 250}, 160);
  ASSERT_EQ(frames.size(), 2u);
  // s = 80 + 140 t: 100 mm at t = 0.143 s, 250 mm at t = 1.214 s.
  EXPECT_EQ(frames[0].second, "t = 0.1 s, s = 100 mm");
  EXPECT_EQ(frames[1].second, "t = 1.2 s, s = 250 mm");
  EXPECT_EQ(frames[0].first.cols, 160);
  EXPECT_EQ(frames[0].first.rows, 120);
}

// Wheel angles integrate the step rates at the microsteps per revolution the caller gives.
TEST(Scene, PosesTurnTheWheelsAtTheGivenStepsPerRevolution) {
  TelemetryTable t;
  for (const char* c : {"t_s", "x_mm", "y_mm", "heading_rad", "v_left_sps", "v_right_sps"}) t.add_column(c);
  for (int i = 0; i <= 100; ++i) {
    const double row[] = {i * 0.01, 0.0, 0.0, 0.0, 1600.0, -800.0};
    for (std::size_t c = 0; c < 6; ++c) t.columns[c].push_back(row[c]);
  }
  const auto poses = poses_from_telemetry(t, 1600);
  ASSERT_EQ(poses.size(), 101u);
  EXPECT_NEAR(poses.back().wheel_left_rad, 2 * kPi, 1e-9);  // one second at one revolution per second
  EXPECT_NEAR(poses.back().wheel_right_rad, -kPi, 1e-9);
  EXPECT_EQ(poses.back().pitch_rad, 0.0) << "a log without pitch renders upright";
  t.names[1] = "not_x";
  EXPECT_TRUE(poses_from_telemetry(t, 1600).empty()) << "no axle pose, no poses";
}

}  // namespace
}  // namespace magnav::render

namespace magnav::render {
namespace {

// The HUD says where a sample without an error is: past the end of an open line (a robot
// that stopped beyond its route's end) or off it; a loop has no end to be past.
TEST(RunHud, ASampleWithoutAnErrorIsPastTheEndOrOffTheLine) {
  Track open = build_track("open", {}, {{PieceKind::straight, 1000.0, 0.0}});
  open.line_width_mm = 15.0;
  EXPECT_EQ(hud_error_text(1.25, 500.0, open), "error +1.2 mm");
  EXPECT_EQ(hud_error_text(NAN, 500.0, open), "off the line");
  EXPECT_EQ(hud_error_text(NAN, 995.0, open), "past the end");
  EXPECT_EQ(hud_error_text(NAN, 980.0, open), "off the line") << "more than a line width short of the end";
  Track loop = open;
  loop.closed = true;
  EXPECT_EQ(hud_error_text(NAN, 995.0, loop), "off the line");
}

}  // namespace
}  // namespace magnav::render
