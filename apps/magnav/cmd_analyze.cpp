// magnav analyze: telemetry + track -> metrics.json per run and Table I.
// magnav check: metrics.json vs a limits file -> exit 0 (all hold) or 1 (violations).
#include <cctype>
#include <cstdio>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "analysis/analyze.hpp"
#include "analysis/limits.hpp"
#include "analysis/report.hpp"
#include "apps/magnav/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_reader.hpp"
#include "core/track_json.hpp"

namespace magnav::cli {

namespace {

std::string slug(const std::string& name) {
  std::string s;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (!s.empty() && s.back() != '-') {
      s += '-';
    }
  }
  while (!s.empty() && s.back() == '-') s.pop_back();
  return s.empty() ? "run" : s;
}

std::string stem(const std::string& path) {
  auto slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  auto dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

struct AnalyzeArgs {
  std::vector<std::string> logs;
  std::vector<std::string> names;
  std::string track;
  std::string out;
  std::string channel = "auto";
  AnalysisOptions opt;
};

int run_analyze(const AnalyzeArgs& a) {
  if (!a.names.empty() && a.names.size() != a.logs.size()) {
    throw InputError("--name given " + std::to_string(a.names.size()) + " times for " +
                     std::to_string(a.logs.size()) + " logs: give one name per log, or none");
  }
  Track track = load_track_file(a.track);
  AnalysisOptions opt = a.opt;
  opt.align.channel = a.channel == "true" ? ErrorChannel::truth
                      : a.channel == "estimated" ? ErrorChannel::estimated
                                                 : ErrorChannel::automatic;
  // Everything is computed before anything is written: a bad second log leaves no output.
  std::vector<RunMetrics> runs;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < a.logs.size(); ++i) {
    std::fprintf(stderr, "analyze: %s\n", a.logs[i].c_str());
    runs.push_back(analyze_telemetry_file(a.logs[i], track, opt));
    names.push_back(a.names.empty() ? stem(a.logs[i]) : a.names[i]);
  }
  ResultsTable table = build_results_table(runs, names, track);
  std::string md = table_to_markdown(table);
  if (!a.out.empty()) {
    std::set<std::string> used;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      std::string dir = a.out;
      if (runs.size() > 1) {
        std::string s = slug(names[i]);
        for (int k = 2; used.contains(s); ++k) s = slug(names[i]) + "-" + std::to_string(k);
        used.insert(s);
        dir += "/" + s;
      }
      nlohmann::json j = metrics_to_json(runs[i], {names[i], a.logs[i], a.track});
      write_file_atomically(dir + "/metrics.json", j.dump(2) + "\n");
    }
    write_file_atomically(a.out + "/table1.md", md);
    write_file_atomically(a.out + "/table1.csv", table_to_csv(table));
    write_file_atomically(a.out + "/table1.tex", table_to_latex(table));
    std::fprintf(stderr, "analyze: wrote %s\n", a.out.c_str());
  }
  std::printf("%s", md.c_str());
  return 0;
}

int run_check(const std::string& metrics_path, const std::string& limits_path) {
  nlohmann::json metrics = parse_json_file(metrics_path);
  if (!metrics.is_object()) throw InputError(metrics_path + ": expected a metrics object");
  std::vector<Limit> limits = limits_from_json(parse_json_file(limits_path), limits_path);
  std::vector<std::string> violations = check_limits(metrics, limits, limits_path);
  for (const std::string& v : violations) std::printf("FAIL %s\n", v.c_str());
  if (violations.empty()) {
    std::printf("check: all %zu limits hold for %s\n", limits.size(), metrics_path.c_str());
    return 0;
  }
  std::printf("check: %zu of %zu limits violated for %s\n", violations.size(), limits.size(), metrics_path.c_str());
  return 1;
}

}  // namespace

void add_analyze_commands(CLI::App& app, Action& action) {
  auto a = std::make_shared<AnalyzeArgs>();
  CLI::App* an = app.add_subcommand("analyze", "Deviation per track segment, Table I and metrics.json from telemetry");
  an->add_option("LOGS", a->logs, "telemetry CSV files (one run each)")->required()->check(CLI::ExistingFile);
  an->add_option("--track", a->track, "track JSON file")->required();
  an->add_option("--name", a->names, "column name in Table I, once per log (default: file name)");
  an->add_option("--out", a->out, "folder for metrics.json and table1.{md,csv,tex}");
  an->add_option("--channel", a->channel, "error channel: true (ground truth), estimated (robot's), auto")
      ->check(CLI::IsMember({"auto", "true", "estimated"}))
      ->capture_default_str();
  an->add_option("--lost-threshold-mm", a->opt.metrics.lost_threshold_mm, "|e_true| beyond which the line is lost")
      ->check(CLI::PositiveNumber)->capture_default_str();
  an->add_option("--lost-time-s", a->opt.metrics.lost_time_s, "how long the line must be lost to end the run")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  an->add_option("--fall-deg", a->opt.metrics.fall_deg, "|pitch| beyond which the robot fell")
      ->check(CLI::PositiveNumber)->capture_default_str();
  an->add_option("--steady-skip-mm", a->opt.metrics.steady_skip_mm, "curve steady state starts this far into the curve")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  an->add_option("--sensor-lead-mm", a->opt.align.sensor_lead_mm, "added to s_odom_mm for logs without a pose")
      ->capture_default_str();
  an->callback([&action, a] { action = [a] { return run_analyze(*a); }; });

  auto metrics = std::make_shared<std::string>();
  auto limits = std::make_shared<std::string>();
  CLI::App* ck = app.add_subcommand("check", "Check metrics.json against limits; exit 1 on any violation");
  ck->add_option("METRICS", *metrics, "metrics.json from analyze or simulate")->required();
  ck->add_option("--limits", *limits, "limits JSON file")->required();
  ck->callback([&action, metrics, limits] { action = [metrics, limits] { return run_check(*metrics, *limits); }; });
}

}  // namespace magnav::cli
