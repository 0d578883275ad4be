#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_support.hpp"

namespace magnav {
namespace {

using test::run_magnav;

TEST(Cli, TrackInfoPrintsJson) {
  auto r = run_magnav("track info '" + test::source_path("scenarios/tracks/paper.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["length_mm"].get<double>(), 2742, 0.01);
  EXPECT_EQ(j["pieces"].size(), 7u);
  EXPECT_TRUE(j["regions"].is_array());
}

TEST(Cli, BadTrackFileExits2NamingTheFile) {
  test::TempDir dir;
  std::string path = dir.write("bad.json", R"({"start": {"x_mm": 0, "y_mm": 0}, "pieces": [{"kind": "straight", "length_mm": -1}]})");
  auto r = run_magnav("track info '" + path + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(path + ": /pieces/0/length_mm: must be > 0"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  // One line only.
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

TEST(Cli, UsageErrorsExit2AndHelpExits0) {
  EXPECT_EQ(run_magnav("").exit_code, 2);
  EXPECT_EQ(run_magnav("frobnicate").exit_code, 2);
  EXPECT_EQ(run_magnav("track info").exit_code, 2);
  EXPECT_EQ(run_magnav("track info /nonexistent.json").exit_code, 2);
  auto help = run_magnav("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("track"), std::string::npos);
  EXPECT_EQ(run_magnav("track info --help").exit_code, 0);
}

// The pipeline must stay Qt-free: Debian's OpenCV meta package would drag Qt in.
TEST(Cli, BinaryDoesNotLinkQt) {
  test::TempDir dir;
  std::string cmd = std::string("ldd '") + MAGNAV_BINARY + "' > '" + dir.file("ldd") + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::string libs = test::slurp(dir.file("ldd"));
  ASSERT_NE(libs.find("libc.so"), std::string::npos) << "ldd output looks wrong: " << libs;
  EXPECT_EQ(libs.find("libQt"), std::string::npos) << libs;
}

}  // namespace
}  // namespace magnav
