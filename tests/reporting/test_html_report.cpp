// The HTML report's content, without a browser (tests/report opens the pages in one): the
// Table I a report rebuilds from metrics.json alone is analyze's, the best of each row is
// marked only where it is a fair comparison, checks show as they fall, names are escaped,
// and the same report gives the same bytes.
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "analysis/analyze.hpp"
#include "analysis/check_report.hpp"
#include "analysis/limits.hpp"
#include "analysis/metrics_json.hpp"
#include "analysis/report.hpp"
#include "core/track_file.hpp"
#include "core/track_json.hpp"
#include "reporting/html_report.hpp"
#include "tests/support/analysis_calls.hpp"
#include "tests/support/synthetic_log.hpp"
#include "tests/support/test_support.hpp"

namespace magnav {
namespace {

using test::make_log;
using test::paper_track;
using test::SyntheticLog;

// A loop of two straights and two half circles, its regions declared.
const Track& loop() {
  static const Track t = track_from_json(nlohmann::json::parse(R"({"name": "loop", "closed": true,
      "start": {"x_mm": 0, "y_mm": 0, "heading_deg": 0},
      "pieces": [{"kind": "straight", "length_mm": 600}, {"kind": "arc", "direction": "left", "angle_deg": 180, "radius_mm": 200},
                 {"kind": "straight", "length_mm": 600}, {"kind": "arc", "direction": "left", "angle_deg": 180, "radius_mm": 200}],
      "regions": [{"name": "back", "kind": "straight", "s_start_mm": 50, "s_end_mm": 550},
                  {"name": "bend", "kind": "curve", "s_start_mm": 600, "s_end_mm": 1228.3}]})"),
                                         "loop");
  return t;
}

// A run read back as a report reads it: through metrics.json.
RunMetrics read_back(const RunMetrics& m) {
  return metrics_from_json(metrics_to_json(m, {"run", "run.csv", "track.json"}), "metrics.json");
}

TEST(HtmlReport, TableIFromTheRunsOwnSegmentsIsTheTrackTable) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const bool on_loop = trial % 2 == 1;
    const Track& track = on_loop ? loop() : paper_track();
    std::vector<RunMetrics> runs, read;
    for (int k = 0; k < 2; ++k) {
      SyntheticLog spec;
      spec.s_end_mm = track.length_mm * (on_loop ? 0.5 + 2.0 * u(rng) : 0.1 + 0.9 * u(rng));
      const double a = 1 + 30 * u(rng), at = track.length_mm * u(rng);
      spec.e_true = [=](double s, double) { return std::abs(s - at) < 30 ? a : 0.3 * std::sin(s / 90.0); };
      spec.pitch_deg = [](double t) { return std::sin(t); };
      runs.push_back(test::analyze_table(make_log(track, spec), track, {}, "synthetic.csv"));
      read.push_back(read_back(runs.back()));
    }
    const ResultsTable from_track = build_results_table(runs, {"a", "b"}, track);
    const ResultsTable from_file = build_results_table_from_segments(read, {"a", "b"});
    EXPECT_EQ(table_to_markdown(from_file), table_to_markdown(from_track)) << "trial " << trial;
    EXPECT_EQ(from_file.metric_paths, from_track.metric_paths);
  }
}

TEST(HtmlReport, TheBestOfARowIsMarkedAmongTheRunsThatCompleted) {
  SyntheticLog aborted, good, worse;
  aborted.s_end_mm = 700;
  aborted.e_true = [](double s, double) {
    return s > 650 ? 41.0 : 0.1;
  };  // lost at 650 mm: small RMSE over what it drove
  good.e_true = [](double, double) { return 15.0; };
  worse.e_true = [](double, double) { return 20.0; };
  Report rep;
  for (const auto& [name, spec] : {std::pair{"aborted", aborted}, std::pair{"good", good}, std::pair{"worse", worse}}) {
    ReportRun r;
    r.name = name;
    r.metrics = read_back(test::analyze_table(make_log(paper_track(), spec), paper_track(), {}, "synthetic.csv"));
    rep.runs.push_back(r);
  }
  ASSERT_EQ(rep.runs[0].metrics.status, RunStatus::track_lost);
  ASSERT_LT(*rep.runs[0].metrics.primary.overall.rmse_mm, *rep.runs[1].metrics.primary.overall.rmse_mm);
  const std::string html = report_to_html(rep);
  const auto best = [&](int run, const std::string& path) {
    return html.find("class=\"num best\" data-run=\"" + std::to_string(run) + "\" data-path=\"" + path + "\"") !=
           std::string::npos;
  };
  EXPECT_TRUE(best(1, "overall.rmse_mm"));
  EXPECT_FALSE(best(0, "overall.rmse_mm"));  // lower, but over 700 mm of 2742
  EXPECT_FALSE(best(2, "overall.rmse_mm"));
  EXPECT_TRUE(best(1, "distance_mm") && best(2, "distance_mm"));  // a tie: both drove the whole track
  EXPECT_FALSE(best(0, "distance_mm"));
  for (const char* id :
       {"id=\"comparison\"", "id=\"run-aborted\"", "id=\"run-good\"", "id=\"run-worse\"", "id=\"comparison-table1\""}) {
    EXPECT_NE(html.find(id), std::string::npos) << id;
  }
  // A run on another track (the figure-eight's 4027 mm): nothing is the best of anything,
  // and the page says why.
  Report mixed = rep;
  const Track eight = load_track_file(test::source_path("scenarios/tracks/figure-eight.json"));
  ReportRun other;
  other.name = "eight";
  other.metrics = read_back(test::analyze_table(make_log(eight, good), eight, {}, "synthetic.csv"));
  mixed.runs.push_back(other);
  const std::string across = report_to_html(mixed);
  EXPECT_EQ(across.find("class=\"num best\""), std::string::npos);
  EXPECT_NE(across.find("scored along different tracks"), std::string::npos);
}

TEST(HtmlReport, ChecksShowAsTheyFallAndNamesAreEscaped) {
  SyntheticLog spec;
  spec.e_true = [](double, double) { return 1.0; };
  ReportRun r;
  r.name = "<script>alert(1)</script> & co";
  r.metrics = read_back(test::analyze_table(make_log(paper_track(), spec), paper_track(), {}, "synthetic.csv"));
  r.doc = metrics_to_json(r.metrics, {r.name, "run.csv", "track.json"});
  const auto limits = limits_from_json(nlohmann::json::parse(R"({"limits": [{"path": "overall.rmse_mm", "max": 0.5},
                                                                             {"path": "status", "equals": "completed"}]})"),
                                       "limits.json");
  CheckReport c;
  c.limits_file = "limits.json";
  c.limits = evaluate_limits(r.doc, limits, "limits.json");
  r.checks = c;
  Report rep;
  rep.title = "t";
  rep.runs.push_back(r);
  const std::string html = report_to_html(rep);
  EXPECT_NE(html.find(R"(<tr class="check fail" data-path="overall.rmse_mm" data-ok="false")"), std::string::npos);
  EXPECT_NE(html.find(R"(<tr class="check pass" data-path="status" data-ok="true")"), std::string::npos);
  EXPECT_NE(html.find("✗ Failed: 1 of 2 checks."), std::string::npos);
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt; &amp; co"), std::string::npos);
  EXPECT_EQ(report_to_html(rep), html);
  // A single run has its own Table I and no comparison.
  EXPECT_NE(html.find("-table1\"><h3>Table I</h3>"), std::string::npos);
  EXPECT_EQ(html.find("id=\"comparison\""), std::string::npos);
}

TEST(HtmlReport, AnSvgFigureIsInlinedWithoutItsXmlProlog) {
  Report rep;
  ReportRun r;
  r.name = "run";
  r.figures.push_back(
      {"pitch", "Pitch",
       "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"1050\" height=\"620\" "
       "viewBox=\"0 0 1050 620\"><rect/></svg>\n"});
  rep.runs.push_back(r);
  const std::string html = report_to_html(rep);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  EXPECT_NE(
      html.find(R"(<figure id="run-run-pitch" style="max-width: 525px"><svg role="img" aria-label="Pitch" xmlns=)"),
      std::string::npos);
}

}  // namespace
}  // namespace magnav
