#include <filesystem>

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


// magnav validate over the shipped spec, small: every Table I cell with its role, channel,
// band and the paper's value; the figures; a bad spec refused before anything is written.
TEST(Cli, ValidateWritesEveryCellWithItsRoleAndBand) {
  test::TempDir dir;
  const std::string spec = test::source_path("scenarios/validation/paper-validation.json");
  auto r = run_magnav("validate --spec '" + spec + "' --scenarios '" + test::source_path("scenarios") +
                      "' --samples 3 --trajectories 2 --out '" + dir.file("v") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("validate: 3 parameter sets"), std::string::npos) << r.err;
  for (const char* f : {"validation.json", "validation.md", "samples.csv", "validation-bands.png", "validation-bands.svg",
                        "validation-sensitivity.png", "validation-sensitivity.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file(std::string("v/") + f))) << f;
  }
  const auto j = nlohmann::json::parse(test::slurp(dir.file("v/validation.json")));
  const auto declared = nlohmann::json::parse(test::slurp(spec));
  ASSERT_EQ(j["cells"].size(), declared["cells"].size());
  std::size_t calibrated = 0;
  for (std::size_t i = 0; i < j["cells"].size(); ++i) {
    const auto& c = j["cells"][i];
    EXPECT_EQ(c["name"], declared["cells"][i]["name"]);
    EXPECT_EQ(c["role"], declared["cells"][i]["role"]);
    EXPECT_TRUE(c.contains("median") && c.contains("p05") && c.contains("p95") && c.contains("paper") && c.contains("channel"));
    calibrated += c["role"] == "calibrated" ? 1 : 0;
  }
  EXPECT_LE(calibrated, 3u);
  EXPECT_EQ(j["samples"]["count"], 3);
  EXPECT_EQ(j["parameters"].size(), declared["parameters"].size());

  const std::string bad = dir.write("bad.json", test::slurp(spec).replace(test::slurp(spec).find("\"samples\": 1000"), 14, "\"samples\": -1"));
  auto b = run_magnav("validate --spec '" + bad + "' --scenarios '" + test::source_path("scenarios") + "' --out '" + dir.file("w") + "'");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find(bad + ": /samples"), std::string::npos) << b.err;
  EXPECT_EQ(b.err.find('\n'), b.err.size() - 1) << b.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("w")));
}

}  // namespace
}  // namespace magnav
