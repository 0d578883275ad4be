// A ROS 2 bag through the magnav program, as a robot's user runs it: the bag the MCAP
// reference writer made (tests/fixtures/bags) analysed with no --topic gives the figures of
// the same run's CSV; log info lists its topics; a wrong topic is refused in one line.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_support.hpp"

namespace magnav {
namespace {

using test::run_magnav;

const std::string kCourse = test::source_path("tests/fixtures/competition-course.csv");
std::string bag_fixture(const std::string& name) { return test::source_path("tests/fixtures/bags/" + name); }
std::string quoted(const std::string& s) { return "'" + s + "'"; }

nlohmann::json metrics_of(const std::string& dir) {
  std::ifstream in(dir + "/metrics.json");
  return nlohmann::json::parse(in);
}

// Every number of `a` within 1e-9 (relative) of `b`'s, every other value equal, but for
// what names the input (its file and the run's name, from the file's).
void expect_same_figures(const nlohmann::json& a, const nlohmann::json& b, const std::string& path = "") {
  if (path == "/inputs" || path == "/name") return;
  ASSERT_EQ(a.type(), b.type()) << path;
  if (a.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (auto it = a.begin(); it != a.end(); ++it)
      expect_same_figures(it.value(), b.at(it.key()), path + "/" + it.key());
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (std::size_t i = 0; i < a.size(); ++i) expect_same_figures(a[i], b[i], path + "/" + std::to_string(i));
  } else if (a.is_number_float()) {
    EXPECT_NEAR(a.get<double>(), b.get<double>(), 1e-9 * std::max(1.0, std::abs(b.get<double>()))) << path;
  } else {
    EXPECT_EQ(a, b) << path;
  }
}

// metrics.json of `log` analysed along the course into dir/name (exit 0 asserted).
nlohmann::json analysed(const test::TempDir& dir, const std::string& log, const std::string& name) {
  const auto run =
      run_magnav("analyze " + quoted(log) + " --track " + quoted(kCourse) + " --out " + quoted(dir.file(name)));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return metrics_of(dir.file(name));
}

TEST(CliBags, AnMcapBagIsAnalysedWithNoTopicAsItsCsvIs) {
  test::TempDir dir;
  const nlohmann::json a = analysed(dir, bag_fixture("odom-run.mcap"), "bag");
  const nlohmann::json b = analysed(dir, bag_fixture("odom-run.csv"), "csv");
  EXPECT_GT(a["overall"]["samples"].get<int>(), 200);
  expect_same_figures(a, b);
  // A rosbag2 folder of it (metadata.yaml beside the .mcap) reads the same.
  const std::string folder = dir.file("rosbag2_run");
  std::filesystem::create_directory(folder);
  std::filesystem::copy_file(bag_fixture("odom-run.mcap"), folder + "/rosbag2_run_0.mcap");
  std::ofstream(folder + "/metadata.yaml")
      << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n";
  const auto from_folder = run_magnav("analyze " + quoted(folder) + " --track " + quoted(kCourse) +
                                      " --topic /odom --out " + quoted(dir.file("folder")));
  ASSERT_EQ(from_folder.exit_code, 0) << from_folder.err;
  expect_same_figures(metrics_of(dir.file("folder")), b);
}

TEST(CliBags, ARosbag2FolderOfADb3IsAnalysedAsItsCsvIs) {
  test::TempDir dir;
  const std::string folder = dir.file("rosbag2_db3");
  std::filesystem::create_directory(folder);
  std::filesystem::copy_file(bag_fixture("odom-run.db3"), folder + "/rosbag2_db3_0.db3");
  std::ofstream(folder + "/metadata.yaml") << "rosbag2_bagfile_information:\n  storage_identifier: sqlite3\n";
  expect_same_figures(analysed(dir, folder, "bag"), analysed(dir, bag_fixture("odom-run.csv"), "csv"));
}

// A ROS 1 bag python3-rosbag wrote (bz2 chunks, three topics) analysed with no --topic.
TEST(CliBags, ARos1BagIsAnalysedWithNoTopicAsItsCsvIs) {
  test::TempDir dir;
  const nlohmann::json a = analysed(dir, bag_fixture("odom-run.bag"), "bag");
  EXPECT_GT(a["overall"]["samples"].get<int>(), 200);
  expect_same_figures(a, analysed(dir, bag_fixture("odom-run.csv"), "csv"));
}

// A robot that records only its transform tree: --frame odom:base_link reads its path (1 ms
// after odom-run's stamps), scored as odom-run.csv is.
TEST(CliBags, ABagsTransformTreeIsAnalysedWithFrame) {
  test::TempDir dir;
  const auto tf = run_magnav("analyze " + quoted(bag_fixture("tf-run.mcap")) + " --track " + quoted(kCourse) +
                             " --frame odom:base_link --out " + quoted(dir.file("tf")));
  ASSERT_EQ(tf.exit_code, 0) << tf.err;
  const nlohmann::json a = metrics_of(dir.file("tf")), b = analysed(dir, bag_fixture("odom-run.csv"), "csv");
  EXPECT_EQ(a["overall"]["samples"], b["overall"]["samples"]);
  // The same positions; the clock 1 ms on, its steps rounded anew at 1.7e9 s (to 1e-7 s).
  EXPECT_EQ(a["overall"]["max_abs_mm"], b["overall"]["max_abs_mm"]);
  EXPECT_NEAR(a["overall"]["rmse_mm"].get<double>(), b["overall"]["rmse_mm"].get<double>(), 1e-7);
  const auto bad = run_magnav("analyze " + quoted(bag_fixture("tf-run.mcap")) + " --track " + quoted(kCourse) +
                              " --frame odom --out " + quoted(dir.file("bad")));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--frame odom: expected PARENT:CHILD"), std::string::npos) << bad.err;
}

// --pitch-topic: the IMU's pitch is scored as the log's (metrics.json's pitch figures).
TEST(CliBags, AnImuTopicGivesTheRunItsPitch) {
  test::TempDir dir;
  const auto run = run_magnav("analyze " + quoted(bag_fixture("imu-run.mcap")) + " --track " + quoted(kCourse) +
                              " --pitch-topic /imu --out " + quoted(dir.file("imu")));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json m = metrics_of(dir.file("imu"));
  EXPECT_GT(m["pitch"]["max_abs_deg"].get<double>(), 1.9) << m["pitch"].dump();
  EXPECT_LE(m["pitch"]["max_abs_deg"].get<double>(), 2.0);
  const nlohmann::json plain = analysed(dir, bag_fixture("imu-run.mcap"), "plain");
  EXPECT_TRUE(plain["pitch"]["max_abs_deg"].is_null()) << "no IMU named: no pitch";
}

TEST(CliBags, LogInfoListsTheTopicsAndAWrongTopicIsRefusedInOneLine) {
  const auto info = run_magnav("log info " + quoted(bag_fixture("odom-run.mcap")));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["format"], "MCAP bag");
  ASSERT_EQ(j["topics"].size(), 3u);
  EXPECT_EQ(j["topics"][0]["topic"], "/odom");
  EXPECT_TRUE(j["topics"][0]["read_by_analyze"].get<bool>());
  EXPECT_EQ(j["rows"], 253);
  test::TempDir dir;
  const auto wrong = run_magnav("analyze " + quoted(bag_fixture("odom-run.mcap")) + " --track " + quoted(kCourse) +
                                " --topic /scan --out " + quoted(dir.file("out")));
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.err.find("no topic /scan; the bag has /odom (nav_msgs/msg/Odometry)"), std::string::npos)
      << wrong.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out/metrics.json"))) << "nothing written";
}

}  // namespace
}  // namespace magnav
