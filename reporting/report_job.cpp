#include "reporting/report_job.hpp"

#include <algorithm>
#include <filesystem>

#include "analysis/metrics_json.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/file_bytes.hpp"
#include "core/format.hpp"
#include "core/json_reader.hpp"
#include "core/option_names.hpp"
#include "core/paths.hpp"
#include "reporting/analyze_job.hpp"

namespace magnav {

namespace fs = std::filesystem;

const std::vector<RunFigureFile>& run_figure_files() {
  static const std::vector<RunFigureFile> files = {
      {"error-vs-distance", "Signed lateral error against distance along the track, regions shaded"},
      {"overlay", "The path over the track, coloured by |error|"},
      {"pitch", "Pitch against time"},
  };
  return files;
}

namespace {

std::string file_text(const fs::path& p) { return std::string(FileBytes(p).view()); }

// Why a run's folder has no such figure: what its log lacks, else how to draw it.
std::string missing_figure_note(const RunMetrics& m, const std::string& id, const std::string& dir) {
  if (id == "overlay" && m.s_source != "pose")
    return "No overlay: the log has no pose (x_mm, y_mm or sx_mm, sy_mm), only a distance along the line.";
  if (id == "pitch" && m.pitch_source.empty())
    return "No pitch figure: the log has no pitch (pitch_deg or pitch_true_deg).";
  if (id == "pitch" && m.weighting != Weighting::time)
    return "No pitch figure: it is over time, and the log has no clock (t_s).";
  // The page tells its reader the command line to run: spelled for it.
  return spell_options(
      "No " + id + " figure in " + dir + ": analyse the log with `figures` (or magnav analyze `report`) to draw it.",
      OptionSpelling::cli);
}

// A path inputs names, found: beside the folder first (a run folder names its files so),
// then as written.
std::string input_path(const ReportRun& run, const char* key) {
  if (!run.doc.is_object() || !run.doc.contains("inputs") || !run.doc["inputs"].contains(key)) return "";
  const nlohmann::json& v = run.doc["inputs"][key];
  if (!v.is_string() || v.get<std::string>().empty()) return "";
  const std::string written = v.get<std::string>();
  if (const std::string beside = path_in_folder(run.dir, written); fs::is_regular_file(beside)) return beside;
  return fs::is_regular_file(written) ? written : "";
}

ReportRun load_run(const fs::path& dir, const ReportJob& job) {
  ReportRun r;
  r.dir = dir.string();
  const fs::path metrics = dir / "metrics.json";
  r.doc = parse_json_file(metrics.string());
  RunInputs inputs;
  r.metrics = metrics_from_json(r.doc, metrics.string(), &inputs);
  r.name = inputs.name.empty() ? dir.filename().string() : inputs.name;
  bool missing = false;
  for (const RunFigureFile& f : run_figure_files()) {
    const fs::path svg = dir / (std::string(f.id) + ".svg");
    if (fs::exists(svg)) {
      r.figures.push_back({f.id, f.title, file_text(svg)});
    } else {
      missing = true;
    }
  }
  if (missing && r.figures.empty() && job.draw_figures && !run_log_path(r).empty() && !run_track_path(r).empty()) {
    r.figures = job.draw_figures(r);
  }
  for (const RunFigureFile& f : run_figure_files()) {
    const bool shown =
        std::any_of(r.figures.begin(), r.figures.end(), [&](const ReportFigure& g) { return g.id == f.id; });
    if (!shown) r.notes.push_back(missing_figure_note(r.metrics, f.id, r.dir));
  }
  if (!job.limits.empty() || !job.baseline.empty()) {
    CheckJob check;
    check.metrics = metrics.string();
    check.limits = job.limits;
    check.baseline = job.baseline;
    check.max_regression_pct = job.max_regression_pct;
    r.checks = evaluate_check_job(check);
  }
  return r;
}

// table1.csv's header: the runs' names in the order analyze wrote them ("" when absent).
std::vector<std::string> table_column_names(const fs::path& dir) {
  const fs::path csv = dir / "table1.csv";
  std::vector<std::string> names;
  if (!fs::exists(csv)) return names;
  const std::string text = file_text(csv);
  const std::string header = text.substr(0, text.find('\n'));
  // metric,NAME,"NAME, WITH COMMA",...
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i <= header.size(); ++i) {
    const char c = i < header.size() ? header[i] : ',';
    if (c == '"') {
      if (quoted && i + 1 < header.size() && header[i + 1] == '"')
        cell += '"', ++i;
      else
        quoted = !quoted;
    } else if (c == ',' && !quoted) {
      names.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  if (!names.empty()) names.erase(names.begin());  // "metric"
  return names;
}

// The run folders inside a folder of several analysed logs, in its Table I's order.
std::vector<fs::path> run_folders_in(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.is_directory() && fs::exists(e.path() / "metrics.json")) found.push_back(e.path());
  }
  std::sort(found.begin(), found.end());
  std::vector<fs::path> ordered;
  for (const std::string& name : table_column_names(dir)) {
    const auto it =
        std::find_if(found.begin(), found.end(), [&](const fs::path& p) { return p.filename() == name_slug(name); });
    if (it != found.end()) ordered.push_back(*it), found.erase(it);
  }
  ordered.insert(ordered.end(), found.begin(), found.end());
  return ordered;
}

ReportVideo load_video(const fs::path& video, const ReportJob& job) {
  if (!fs::is_regular_file(video)) throw InputError(video.string() + ": `video`: no such file");
  ReportVideo v;
  v.title = video.filename().string();
  if (job.embed_videos) {
    v.src = "data:video/" + (video.extension() == ".webm" ? std::string("webm") : std::string("mp4")) + ";base64," +
            base64_encode(FileBytes(video).view());
  } else {
    const fs::path page_dir = fs::absolute(job.out).parent_path();
    v.src = fs::relative(fs::absolute(video), page_dir).generic_string();
  }
  return v;
}

}  // namespace

std::string run_log_path(const ReportRun& run) { return input_path(run, "telemetry"); }
std::string run_track_path(const ReportRun& run) { return input_path(run, "track"); }

Report load_report(const ReportJob& job) {
  if (job.dirs.empty()) throw InputError("report: give at least one folder that magnav analyze or simulate wrote");
  Report rep;
  rep.title = job.title;
  std::vector<fs::path> runs;
  std::size_t groups = 0;
  for (const std::string& d : job.dirs) {
    const fs::path dir(d);
    if (!fs::is_directory(dir))
      throw InputError(d + ": not a folder (give the folder magnav analyze `out` or simulate `out` wrote)");
    if (fs::exists(dir / "metrics.json")) {
      runs.push_back(dir);
      continue;
    }
    const std::vector<fs::path> inside = run_folders_in(dir);
    if (inside.empty())
      throw InputError(d + ": no metrics.json here or in its folders: give a folder magnav analyze or simulate wrote");
    runs.insert(runs.end(), inside.begin(), inside.end());
    ++groups;
    if (job.dirs.size() == 1) {
      for (const RunFigureFile& f : run_figure_files()) {
        const fs::path svg = dir / ("comparison-" + std::string(f.id) + ".svg");
        if (fs::exists(svg)) rep.comparison.push_back({f.id, f.title + std::string(", every run"), file_text(svg)});
      }
    }
  }
  if (!job.names.empty() && job.names.size() != runs.size()) {
    throw InputError("report: `name` given " + counted(static_cast<long long>(job.names.size()), "time") + " for " +
                     counted(static_cast<long long>(runs.size()), "run") + ": give one per run or none");
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    rep.runs.push_back(load_run(runs[i], job));
    if (!job.names.empty()) rep.runs.back().name = job.names[i];
  }
  if (rep.runs.size() > 1 && rep.comparison.empty()) {
    rep.comparison_notes.push_back(spell_options(
        groups == 1 && job.dirs.size() == 1
            ? "No comparison figures in " + job.dirs.front() +
                  ": analyse the logs together with `figures` to draw them."
            : std::string("No comparison figures: these runs come from different folders. Analyse the logs together "
                          "(magnav analyze A.csv B.csv `figures` `out` DIR) and report DIR to have them."),
        OptionSpelling::cli));
  }
  for (const std::string& v : job.videos) rep.videos.push_back(load_video(v, job));
  return rep;
}

Report run_report_job(const ReportJob& job, const std::function<void(const std::string&)>& log) {
  if (job.out.empty()) throw InputError("report: give `out` PAGE.html");
  Report rep = load_report(job);
  write_file_atomically(job.out, report_to_html(rep));
  if (log)
    log("wrote " + job.out + " (" + std::to_string(rep.runs.size()) + (rep.runs.size() == 1 ? " run)" : " runs)"));
  return rep;
}

}  // namespace magnav
