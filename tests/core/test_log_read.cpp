// The one log reader: formats told by content, TUM trajectories read as the same run's
// CSV is, a quaternion's yaw for any norm, and bags refused by name with what to do.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/error.hpp"
#include "core/log_read.hpp"
#include "tests/support/test_support.hpp"

namespace magnav {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string refusal(const std::string& path) {
  try {
    read_log(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LogRead, ATumTrajectoryReadsAsTheSameRunsCsv) {
  std::mt19937 rng(4747);
  std::uniform_real_distribution<double> pos(-50.0, 50.0), yaw(-kPi, kPi), norm(0.2, 3.0), tilt(-0.05, 0.05);
  std::string tum = "# timestamp tx ty tz qx qy qz qw\n", csv = "t_s,x_m,y_m,heading_rad\n";
  std::vector<double> yaws;
  for (int i = 0; i < 200; ++i) {
    const double t = 1.7e9 + 0.05 * i, x = pos(rng), y = pos(rng), th = yaw(rng), k = norm(rng);
    // A pure yaw, scaled: its yaw is th whatever the norm.
    const double qz = k * std::sin(th / 2), qw = k * std::cos(th / 2);
    char line[256];
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g 0.3 0 0 %.17g %.17g\n", t, x, y, qz, qw);
    tum += line;
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g\n", t, x, y, th);
    csv += line;
    yaws.push_back(th);
  }
  const TelemetryTable a = parse_tum_trajectory(tum, "run.tum");
  const TelemetryTable b = parse_telemetry_csv(csv, "run.csv");
  for (const TelemetryColumn c : {TelemetryColumn::t_s, TelemetryColumn::x_mm, TelemetryColumn::y_mm}) {
    ASSERT_NE(a.column(c), nullptr);
    ASSERT_EQ(a.column(c)->size(), b.column(c)->size());
    for (std::size_t i = 0; i < a.rows(); ++i) ASSERT_EQ((*a.column(c))[i], (*b.column(c))[i]);
  }
  for (std::size_t i = 0; i < a.rows(); ++i) {
    ASSERT_NEAR(std::remainder((*a.column(TelemetryColumn::heading_rad))[i] - yaws[i], 2 * kPi), 0.0, 1e-12);
  }
  EXPECT_EQ(detect_log_format("run.txt", tum), LogFormat::tum);
  EXPECT_EQ(detect_log_format("run.txt", csv), LogFormat::csv);
}

TEST(LogRead, ATumFileAsSlamWroteItIsRead) {
  // RGB-D SLAM's own output, as evo keeps it for its tests (tests/fixtures/tum/README.md).
  const std::string path = test::source_path("tests/fixtures/tum/freiburg1_xyz-rgbdslam-head.txt");
  const TelemetryTable t = read_log(path);
  ASSERT_EQ(t.rows(), 12u);
  EXPECT_EQ((*t.column(TelemetryColumn::t_s))[0], 1305031102.160407);
  EXPECT_NEAR((*t.column(TelemetryColumn::x_mm))[11], 1238.252, 1e-9);
  EXPECT_NEAR((*t.column(TelemetryColumn::y_mm))[11], 632.818, 1e-9);
  // The yaw from the rotation matrix of the normalised quaternion: atan2(R10, R00).
  const double qx = 0.664967, qy = 0.632747, qz = -0.277169, qw = -0.283951;
  const double n = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
  const double x = qx / n, y = qy / n, z = qz / n, w = qw / n;
  const double r10 = 2 * (x * y + w * z), r00 = 1 - 2 * (y * y + z * z);
  EXPECT_NEAR((*t.column(TelemetryColumn::heading_rad))[11], std::atan2(r10, r00), 1e-12);
}

TEST(LogRead, ATiltedRobotsYawIsItsHeading) {
  // Yaw th after a small roll and pitch (ZYX): the heading is th still.
  const double th = 2.1, roll = 0.04, pitch = -0.03;
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2), cp = std::cos(pitch / 2), sp = std::sin(pitch / 2),
               cy = std::cos(th / 2), sy = std::sin(th / 2);
  const double qw = cr * cp * cy + sr * sp * sy, qx = sr * cp * cy - cr * sp * sy, qy = cr * sp * cy + sr * cp * sy,
               qz = cr * cp * sy - sr * sp * cy;
  char text[256];
  std::snprintf(text, sizeof text, "0 1 2 0 %.17g %.17g %.17g %.17g\n", qx, qy, qz, qw);
  const TelemetryTable t = parse_tum_trajectory(text, "tilted.tum");
  EXPECT_NEAR((*t.column(TelemetryColumn::heading_rad))[0], th, 1e-12);
}

TEST(LogRead, BadTumLinesAndBagsAreRefusedByName) {
  const test::TempDir scratch_dir;  // a fresh folder of this process's own
  const std::filesystem::path dir = scratch_dir.path();
  std::filesystem::create_directories(dir / "bag");
  const auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return (dir / name).string();
  };
  const std::string short_line = write("short.tum", "0 0 0 0 0 0 0 1\n1 0 0 0 0 1\n");
  EXPECT_EQ(refusal(short_line), short_line + ":2: expected 8 fields (timestamp tx ty tz qx qy qz qw), got 6");
  const std::string back = write("back.tum", "1 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n");
  EXPECT_NE(refusal(back).find(back + ":2: time goes backwards"), std::string::npos);
  const std::string mcap = write("run.mcap", std::string("\x89MCAP0\r\n", 8) + "rest");
  EXPECT_NE(refusal(mcap).find(mcap + ": truncated: the MCAP ends at byte 12 without its footer"), std::string::npos)
      << refusal(mcap);
  const std::string ros1 = write("run.bag", "#ROSBAG V2.0\nrest");
  EXPECT_NE(refusal(ros1).find(ros1 + ": byte 13: a record's header past the end (a damaged ROS 1 bag)"),
            std::string::npos)
      << refusal(ros1);
  const std::string db3 = write("run.db3", std::string("SQLite format 3\0rest", 20));
  EXPECT_NE(refusal(db3).find(db3 + ": "), std::string::npos) << refusal(db3);
  EXPECT_NE(refusal(db3).find("SQLite"), std::string::npos) << refusal(db3);
  write("bag/metadata.yaml", "rosbag2_bagfile_information:\n");
  EXPECT_NE(refusal((dir / "bag").string()).find("a rosbag2 folder with no .mcap or .db3 file"), std::string::npos);
  write("bag/run_0.db3", std::string("SQLite format 3\0rest", 20));
  EXPECT_NE(refusal((dir / "bag").string()).find("run_0.db3: "), std::string::npos) << "the file inside is named";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace magnav
