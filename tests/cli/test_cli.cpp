#include <filesystem>
#include <fstream>
#include <sstream>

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
  std::string path =
      dir.write("bad.json", R"({"start": {"x_mm": 0, "y_mm": 0}, "pieces": [{"kind": "straight", "length_mm": -1}]})");
  auto r = run_magnav("track info '" + path + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(path + ": /pieces/0/length_mm: must be > 0"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  // One line only.
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

// The declared tables, as the program prints them, are docs/options.md; and a field of
// each table is an option of the verb that takes it, checked by its declared bounds.
TEST(Cli, OptionsPrintsTheDeclaredTablesAndEachIsAnOption) {
  const auto r = run_magnav("options");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(std::string(MAGNAV_SOURCE_DIR) + "/docs/options.md", std::ios::binary);
  std::ostringstream doc;
  doc << in.rdbuf();
  EXPECT_TRUE(r.out == doc.str()) << "docs/options.md is not what `magnav options` prints";
  const std::string help = run_magnav("analyze --help").out;
  for (const char* flag : {"--lost-threshold-mm", "--route-end-tag", "--segment-window-mm", "--closed",
                           "--line-width-mm", "--max-speed-mm-s", "--t-start"}) {
    EXPECT_NE(help.find(flag), std::string::npos) << flag;
  }
  test::TempDir dir;
  const std::string log = dir.write("log.csv", "t_s,x_mm,y_mm\n0,0,0\n");
  const auto tag = run_magnav("analyze '" + log + "' --track /nonexistent.json --route-end-tag -1");
  EXPECT_EQ(tag.exit_code, 2);
  EXPECT_NE(tag.err.find("--route-end-tag"), std::string::npos) << tag.err;
}

TEST(Cli, UsageErrorsExit2AndHelpExits0) {
  EXPECT_EQ(run_magnav("").exit_code, 2);
  const auto unknown = run_magnav("frobnicate");
  EXPECT_EQ(unknown.exit_code, 2);
  // The word that is no command is named, with the commands there are.
  EXPECT_NE(unknown.err.find("unknown command \"frobnicate\" (one of: track, log, analyze,"), std::string::npos)
      << unknown.err;
  EXPECT_NE(run_magnav("track frob").err.find("magnav track: unknown command \"frob\" (one of: info)"),
            std::string::npos);
  // A number out of its bounds is told in the bounds' words, as a JSON field is.
  const auto negative = run_magnav("track info /nonexistent.json --segment-window-mm -3");
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_NE(negative.err.find("--segment-window-mm: must be >= 0 (got -3)"), std::string::npos) << negative.err;
  EXPECT_EQ(negative.err.find("1797693"), std::string::npos) << negative.err;
  EXPECT_EQ(run_magnav("track info").exit_code, 2);
  EXPECT_EQ(run_magnav("track info /nonexistent.json").exit_code, 2);
  auto help = run_magnav("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("track"), std::string::npos);
  EXPECT_EQ(run_magnav("track info --help").exit_code, 0);
  // Each command's help as a reader takes it: no CLI11 flag syntax, every study named.
  EXPECT_EQ(run_magnav("figures --help").out.find("{false}"), std::string::npos);
  EXPECT_NE(run_magnav("studies --help").out.find("adaptive steering"), std::string::npos);
  // The scripts' --help is their header, no line of their code.
  const auto slurm = test::run_command("'" + test::source_path("scripts/slurm-sweep.sh") + "' --help");
  EXPECT_EQ(slurm.exit_code, 0);
  EXPECT_NE(slurm.out.find("scripts/slurm-sweep.sh SWEEP.json N"), std::string::npos) << slurm.out;
  EXPECT_EQ(slurm.out.find("set -euo"), std::string::npos) << slurm.out;
  EXPECT_EQ(slurm.out.find("repo_root"), std::string::npos) << slurm.out;
}

// The shared libraries a program links, by ldd.
std::string linked_libraries(const std::string& binary) {
  test::TempDir dir;
  const std::string cmd = "ldd '" + binary + "' > '" + dir.file("ldd") + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) return "";
  return test::slurp(dir.file("ldd"));
}

std::string render_binary() { return (std::filesystem::path(MAGNAV_BINARY).parent_path() / "magnav-render").string(); }

// The pipeline must stay Qt-free: Debian's OpenCV meta package would drag Qt in.
TEST(Cli, BinaryDoesNotLinkQt) {
  for (const std::string& binary : {std::string(MAGNAV_BINARY), render_binary()}) {
    const std::string libs = linked_libraries(binary);
    ASSERT_NE(libs.find("libc.so"), std::string::npos) << "ldd output looks wrong: " << libs;
    EXPECT_EQ(libs.find("libQt"), std::string::npos) << binary << ": " << libs;
  }
}

// magnav itself loads no renderer (OpenCV, GL, EGL, OSMesa, FreeType): commands that do not
// draw start without them; the ones that do are handed to magnav-render, options and all.
TEST(Cli, CommandsThatDoNotDrawLoadNoRenderLibrary) {
  const std::string libs = linked_libraries(MAGNAV_BINARY);
  ASSERT_NE(libs.find("libc.so"), std::string::npos) << libs;
  for (const char* lib : {"opencv", "libGL", "libEGL", "OSMesa", "freetype", "avcodec"}) {
    EXPECT_EQ(libs.find(lib), std::string::npos) << lib << " in " << libs;
  }
  EXPECT_NE(linked_libraries(render_binary()).find("opencv"), std::string::npos) << "the renderer is in magnav-render";
  const auto help = run_magnav("figures --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--no-videos"), std::string::npos) << help.out;
  const auto top = run_magnav("--help");
  for (const char* verb : {"figures", "video", "studies", "validate", "simulate", "analyze"}) {
    EXPECT_NE(top.out.find(verb), std::string::npos) << verb;
  }
  // Without magnav-render beside it, a drawing verb says what is missing; the rest still run.
  test::TempDir dir;
  std::filesystem::copy_file(MAGNAV_BINARY, dir.file("magnav"));
  const auto lonely = test::run_command("'" + dir.file("magnav") + "' figures --out '" + dir.file("out") + "'");
  EXPECT_EQ(lonely.exit_code, 2);
  EXPECT_NE(lonely.err.find("needs " + dir.file("magnav-render")), std::string::npos) << lonely.err;
  EXPECT_EQ(test::run_command("'" + dir.file("magnav") + "' track info '" +
                              test::source_path("scenarios/tracks/paper.json") + "'")
                .exit_code,
            0);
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
  for (const char* f : {"validation.json", "validation.md", "samples.csv", "validation-bands.png",
                        "validation-bands.svg", "validation-sensitivity.png", "validation-sensitivity.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file(std::string("v/") + f))) << f;
  }
  const auto j = nlohmann::json::parse(test::slurp(dir.file("v/validation.json")));
  const auto declared = nlohmann::json::parse(test::slurp(spec));
  const std::size_t cells = declared["cells"].size();
  ASSERT_EQ(j["cells"].size(), cells + declared["landmarks"].size()) << "Table I's cells, then the landmarks";
  // Each role as the record gives it, worked out here from the provenance file: input where
  // the spec declares it, calibrated where a fitted parameter names the cell or Table I as a
  // whole, a landmark for a figure's feature, predicted otherwise.
  const auto record = nlohmann::json::parse(test::slurp(test::source_path("scenarios/validation/provenance.json")));
  for (std::size_t i = 0; i < j["cells"].size(); ++i) {
    const auto& c = j["cells"][i];
    const auto& d = i < cells ? declared["cells"][i] : declared["landmarks"][i - cells];
    EXPECT_EQ(c["name"], d["name"]);
    std::string role = i >= cells ? "landmark" : d.value("role", "");
    for (const auto& p : record["parameters"]) {
      if (!role.empty() || p["kind"] != "fitted") continue;
      for (const auto& f : p["fitted_to"]) role = f == "Table I" || f == d["name"] ? "calibrated" : role;
    }
    EXPECT_EQ(c["role"], role.empty() ? "predicted" : role) << c["name"];
    EXPECT_TRUE(c.contains("median") && c.contains("p05") && c.contains("p95") && c.contains("paper") &&
                c.contains("channel"));
  }
  EXPECT_EQ(j["samples"]["count"], 3);
  // Every parameter with its kind and source; every sampled one among them; the knobs fitted
  // to Table I counted against the budget.
  const auto provenance = nlohmann::json::parse(test::slurp(test::source_path("scenarios/validation/provenance.json")));
  ASSERT_EQ(j["parameters"].size(), provenance["parameters"].size());
  std::size_t fitted = 0;
  for (const auto& p : j["parameters"]) {
    EXPECT_TRUE(p.contains("kind") && p.contains("source") && p.contains("value")) << p["path"];
    if (p["kind"] != "fitted") continue;
    ++fitted;
    EXPECT_TRUE(p.contains("fitted_to") && p.contains("commit")) << p["path"];
  }
  for (const auto& q : declared["parameters"]) {
    bool listed = false;
    for (const auto& p : j["parameters"]) listed = listed || (p["path"] == q["path"] && p.contains("prior"));
    EXPECT_TRUE(listed) << q["path"];
  }
  EXPECT_GT(fitted, 0u);
  // A value the columns' scenarios hold differently is given per column, not as the first's.
  for (const auto& p : j["parameters"]) {
    if (p["path"] == "robot.firmware.modality") {
      EXPECT_EQ(p["value"], nlohmann::json({{"ir", "ir"}, {"magnetic", "hall"}}));
    }
    if (p["path"] == "robot.geometry.lookahead_mm") {
      EXPECT_TRUE(p["value"].is_number()) << "one value where they agree";
    }
  }
  EXPECT_EQ(j["unsourced"].size(), 0u) << j["unsourced"].dump()
                                       << ": every model parameter needs an entry in provenance.json";
  EXPECT_EQ(j["calibrated"]["verdict"],
            j["calibrated"]["count"].get<std::size_t>() > 3 ? "over-calibrated" : "within the budget");
  // Each declared variant beside the baseline, each cell with its band and verdict.
  const auto h = nlohmann::json::parse(test::slurp(dir.file("v/hypotheses.json")));
  ASSERT_EQ(h["hypotheses"].size(), declared["hypotheses"].size() + 1);
  EXPECT_EQ(h["hypotheses"][0]["name"], "baseline");
  for (std::size_t i = 1; i < h["hypotheses"].size(); ++i) {
    EXPECT_EQ(h["hypotheses"][i]["name"], declared["hypotheses"][i - 1]["name"]);
    EXPECT_EQ(h["hypotheses"][i]["cells"].size(), cells);
    EXPECT_EQ(h["hypotheses"][i]["landmarks"].size(), declared["landmarks"].size());
  }
  EXPECT_TRUE(j.contains("default") && j.contains("hypotheses")) << "validation.json carries them too";
  EXPECT_TRUE(std::filesystem::exists(dir.file("v/hypotheses.md")));

  const std::string bad = dir.write(
      "bad.json", test::slurp(spec).replace(test::slurp(spec).find("\"samples\": 1000"), 14, "\"samples\": -1"));
  auto b = run_magnav("validate --spec '" + bad + "' --scenarios '" + test::source_path("scenarios") + "' --out '" +
                      dir.file("w") + "'");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find(bad + ": /samples"), std::string::npos) << b.err;
  EXPECT_EQ(b.err.find('\n'), b.err.size() - 1) << b.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("w")));
}

}  // namespace
}  // namespace magnav
