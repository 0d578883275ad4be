#include "reporting/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "analysis/metric_registry.hpp"
#include "analysis/report.hpp"
#include "core/format.hpp"
#include "core/run_status.hpp"

namespace magnav {

namespace {

// The page's whole style: a column that narrows to a phone, tables that scroll inside
// their box rather than widen the page, figures scaled to the column at their own aspect,
// and a print layout with one run to a page.
constexpr const char* kStyle = R"(
:root { --ink: #1b1f24; --pale: #5b6470; --line: #d0d7de; --good: #1a7f37; --bad: #cf222e; --best: #fff3bf; }
* { box-sizing: border-box; }
body { margin: 0; color: var(--ink); font: 16px/1.45 system-ui, -apple-system, "Segoe UI", sans-serif; }
header, main { max-width: 72rem; margin: 0 auto; padding: 0 1rem; }
h1 { font-size: 1.6rem; margin: 1rem 0 0.3rem; }
h2 { font-size: 1.3rem; margin: 2rem 0 0.5rem; border-bottom: 1px solid var(--line); }
h3 { font-size: 1.05rem; margin: 1.2rem 0 0.4rem; }
p, li, dd { overflow-wrap: anywhere; }
nav ol { padding-left: 1.2rem; margin: 0.3rem 0; }
dl.summary { display: grid; grid-template-columns: max-content 1fr; gap: 0.1rem 1rem; margin: 0.5rem 0; }
dl.summary dt { color: var(--pale); }
dl.summary dd { margin: 0; }
.scroll { overflow-x: auto; max-width: 100%; }
table { border-collapse: collapse; font-size: 0.9rem; margin: 0.3rem 0; }
th, td { border: 1px solid var(--line); padding: 0.2rem 0.45rem; text-align: left; vertical-align: top; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
th { background: #f6f8fa; }
th[data-sort] { cursor: pointer; }
td.best { background: var(--best); font-weight: 600; }
.pass { color: var(--good); }
.fail { color: var(--bad); font-weight: 600; }
.status { display: inline-block; padding: 0 0.5rem; border-radius: 0.8rem; color: #fff; font-size: 0.9rem; vertical-align: middle; }
.status.completed { background: var(--good); }
.status.track_lost, .status.fell { background: var(--bad); }
figure { margin: 0.8rem 0; }
figure svg { display: block; width: 100%; height: auto; }
figcaption { color: var(--pale); font-size: 0.9rem; }
video { width: 100%; max-width: 60rem; }
.note { color: var(--pale); }
@media print {
  nav, video { display: none; }
  .scroll { overflow: visible; }
  table { font-size: 7.5pt; }
  figure { break-inside: avoid; }
  section.run { break-before: page; }
}
)";

// Sorting by a column's header, for the tables that declare it; the page reads the same
// without it.
constexpr const char* kScript = R"(
document.querySelectorAll('th[data-sort]').forEach(function (th) {
  th.addEventListener('click', function () {
    var body = th.closest('table').tBodies[0], col = th.cellIndex, up = th.dataset.dir !== 'up';
    var key = function (tr) { var t = tr.cells[col].textContent.replace(/[^0-9.+-]/g, ''); var v = parseFloat(t); return isNaN(v) ? Infinity : v; };
    Array.from(body.rows).sort(function (a, b) { return up ? key(a) - key(b) : key(b) - key(a); }).forEach(function (tr) { body.appendChild(tr); });
    th.dataset.dir = up ? 'up' : 'down';
  });
});
)";

std::string number_or_dash(const std::optional<double>& v, const char* f) {
  return v ? format(f, *v) : std::string("—");
}

// A table cell with a figure of metrics.json: the text shown and where it came from.
std::string number_cell(const std::string& text, const std::string& path, const std::string& extra_class = "") {
  return "<td class=\"num" + (extra_class.empty() ? "" : " " + extra_class) + "\" data-path=\"" + markup_escape(path) +
         "\">" + markup_escape(text) + "</td>";
}

std::string text_cell(const std::string& text, const std::string& extra = "") {
  return "<td" + extra + ">" + markup_escape(text) + "</td>";
}

std::string scroll_table(const std::string& head, const std::string& rows, const std::string& cls) {
  return "<div class=\"scroll\"><table class=\"" + cls + "\"><thead>" + head + "</thead><tbody>\n" + rows +
         "</tbody></table></div>\n";
}

// An SVG file as an element of the page: the XML prolog dropped, named for a screen reader.
std::string inline_svg(const std::string& svg, const std::string& title) {
  const std::size_t at = svg.find("<svg");
  if (at == std::string::npos) return "";
  return "<svg role=\"img\" aria-label=\"" + markup_escape(title) + "\"" + svg.substr(at + 4);
}

// The figure's drawn width (its root's width="..."), 0 when it has none.
double svg_width_px(const std::string& svg) {
  const std::size_t root = svg.find("<svg");
  const std::size_t at = root == std::string::npos ? root : svg.find(" width=\"", root);
  if (at == std::string::npos) return 0.0;
  return std::atof(svg.c_str() + at + 8);
}

// Each figure at most half its drawn width (they are drawn for a dense screen), so that
// the text of every figure shows at one size; narrower on a narrow screen.
std::string figures_html(const std::vector<ReportFigure>& figures, const std::string& anchor) {
  std::string s;
  for (const ReportFigure& f : figures) {
    const double w = svg_width_px(f.svg);
    s += "<figure id=\"" + anchor + "-" + f.id + "\"" +
         (w > 0 ? format(" style=\"max-width: %.0fpx\"", w / 2) : std::string()) + ">" + inline_svg(f.svg, f.title) +
         "<figcaption>" + markup_escape(f.title) + "</figcaption></figure>\n";
  }
  return s;
}

std::string notes_html(const std::vector<std::string>& notes) {
  std::string s;
  for (const std::string& n : notes) s += "<p class=\"note\">" + markup_escape(n) + "</p>\n";
  return s;
}

// "track lost": the status as metrics.json names it, in words.
std::string status_words(const RunMetrics& m) {
  std::string w = run_status_name(m.status);
  std::replace(w.begin(), w.end(), '_', ' ');
  return w;
}

std::string status_badge(const RunMetrics& m) {
  const std::string st = run_status_name(m.status);
  return "<span class=\"status " + st + "\" data-status=\"" + st + "\">" + status_words(m) + "</span>";
}

std::string summary_html(const ReportRun& r) {
  const RunMetrics& m = r.metrics;
  const auto item = [](const std::string& term, const std::string& value, const std::string& path = "") {
    return "<dt>" + term + "</dt><dd" + (path.empty() ? "" : " data-path=\"" + path + "\"") + ">" +
           markup_escape(value) + "</dd>\n";
  };
  std::string s = "<dl class=\"summary\">\n";
  s += item("status", status_words(m) + ": " + m.status_reason);
  s += item(
      "distance",
      format("%.0f mm", m.distance_mm) + format(" of a %.0f mm ", m.track_length_mm) + (m.closed ? "loop" : "track"),
      "distance_mm");
  if (m.closed) s += item("laps", std::to_string(m.laps_completed) + " driven start line to start line");
  if (m.duration_s) s += item("duration", format("%.2f s", *m.duration_s), "duration_s");
  s += item("error channel", m.primary.channel == Channel::estimated ? "the robot's own estimate" : "physical (true)");
  s += item("weighting",
            m.weighting == Weighting::time ? "time (the log's clock)" : "distance travelled (the log has no clock)");
  s += item("samples", format("%zu scored of %zu", m.samples_scored, m.samples_total));
  if (r.doc.contains("inputs")) {
    const nlohmann::json& in = r.doc["inputs"];
    if (in.contains("telemetry") && in["telemetry"].is_string()) s += item("log", in["telemetry"].get<std::string>());
    if (in.contains("track") && in["track"].is_string()) s += item("track", in["track"].get<std::string>());
  }
  s += item("folder", r.dir);
  return s + "</dl>\n";
}

std::string checks_html(const CheckReport& c, const std::string& anchor) {
  const bool base = !c.baseline_file.empty();
  std::string head = "<tr><th>figure</th><th>limit</th><th>value</th>";
  if (base) head += "<th>baseline</th><th>change</th>";
  head += "<th>check</th></tr>";
  std::string rows;
  for (const CheckRow& row : check_rows(c)) {
    rows += "<tr class=\"check " + std::string(row.ok ? "pass" : "fail") + "\" data-path=\"" + markup_escape(row.path) +
            "\" data-ok=\"" + (row.ok ? "true" : "false") + "\"" +
            (row.failure.empty() ? "" : " title=\"" + markup_escape(row.failure) + "\"") + ">";
    rows += text_cell(row.path) + text_cell(row.limit) + text_cell(row.value, " class=\"num\"");
    if (base) rows += text_cell(row.baseline, " class=\"num\"") + text_cell(row.change, " class=\"num\"");
    rows += std::string("<td>") + (row.ok ? "✓ pass" : "✗ fail") + "</td></tr>\n";
  }
  std::string s = "<section id=\"" + anchor + "-checks\"><h3>Checks</h3>\n";
  std::string against = c.limits_file.empty() ? "" : "limits " + c.limits_file;
  if (base)
    against +=
        (against.empty() ? "" : " and ") +
        ("baseline " + c.baseline_file + format(" (at most %s %% worse)", number_text(c.max_regression_pct).c_str()));
  s += "<p>Against " + markup_escape(against) + ".</p>\n";
  s += scroll_table(head, rows, "checks");
  const bool ok = c.failures() == 0;
  s += "<p class=\"" + std::string(ok ? "pass" : "fail") + "\" data-checks=\"" + (ok ? "passed" : "failed") + "\">" +
       (ok ? "✓ Passed: " : "✗ Failed: ") + markup_escape(check_summary(c)) + "</p>\n";
  for (const CheckRow& row : check_rows(c)) {
    if (!row.failure.empty()) s += "<p class=\"fail\">✗ " + markup_escape(row.failure) + "</p>\n";
  }
  return s + "</section>\n";
}

std::string regions_html(const RunMetrics& m, const std::string& anchor) {
  const std::string head =
      "<tr><th>region</th><th>kind</th><th>shape</th><th data-sort>lap</th><th>s (mm)</th><th data-sort>samples</th>"
      "<th data-sort>max |e| (mm)</th><th data-sort>RMSE (mm)</th><th data-sort>mean e (mm)</th><th data-sort>median "
      "|e| (mm)</th>"
      "<th data-sort>std e (mm)</th></tr>";
  std::string rows;
  for (const RegionRow& r : region_rows(m)) {
    rows += "<tr>" + text_cell(r.name) + text_cell(r.kind) + text_cell(r.shape) + text_cell(r.lap, " class=\"num\"") +
            text_cell(r.s_range, " class=\"num\"") + number_cell(r.samples, r.path + ".samples") +
            number_cell(r.max_abs, r.path + ".max_abs_mm") + number_cell(r.rmse, r.path + ".rmse_mm") +
            number_cell(r.mean_signed, r.path + ".mean_signed_mm") +
            number_cell(r.median_abs, r.path + ".median_abs_mm") + number_cell(r.std, r.path + ".std_mm") + "</tr>\n";
  }
  return "<section id=\"" + anchor + "-regions\"><h3>Regions" + (m.closed ? ", lap by lap" : "") + "</h3>\n<p>" +
         markup_escape(regions_caption(m)) + "</p>\n" + scroll_table(head, rows, "regions") + "</section>\n";
}

// Table I; a cell that is a number carries its row's path (a column per run: data-run).
std::string table1_html(const ResultsTable& t, const std::string& id) {
  std::string head = "<tr><th>Performance Metric</th>";
  for (const std::string& n : t.run_names) head += "<th>" + markup_escape(n) + "</th>";
  head += "</tr>";
  std::string rows;
  for (std::size_t r = 0; r < t.metric_names.size(); ++r) {
    rows += "<tr><th>" + markup_escape(t.metric_names[r]) + "</th>";
    for (std::size_t c = 0; c < t.cells[r].size(); ++c) {
      const std::string& v = t.cells[r][c];
      const bool number = !t.metric_paths[r].empty() && t.cell_is_number[r][c];
      rows += number ? "<td class=\"num\" data-run=\"" + std::to_string(c) + "\" data-path=\"" + t.metric_paths[r] +
                           "\">" + markup_escape(v) + "</td>"
                     : text_cell(v);
    }
    rows += "</tr>\n";
  }
  return "<section id=\"" + id + "\"><h3>Table I</h3>\n" + scroll_table(head, rows, "table1") + "</section>\n";
}

// What was not scored and why, the projection's self-check, the options and (simulated
// runs) the simulation's own record: each a flat object of metrics.json, listed as it is.
std::string left_out_html(const ReportRun& r, const std::string& anchor) {
  const auto listing = [&](const char* key, const std::string& title) {
    if (!r.doc.contains(key) || !r.doc[key].is_object()) return std::string();
    std::string rows;
    for (const auto& [k, v] : r.doc[key].items()) {
      const std::string path = std::string(key) + "." + k;
      rows += "<tr>" + text_cell(k) +
              (v.is_number() ? number_cell(number_text(v.get<double>()), path)
                             : text_cell(v.is_string() ? v.get<std::string>() : v.dump())) +
              "</tr>\n";
    }
    return "<h3>" + title + "</h3>\n" +
           scroll_table("<tr><th>" + std::string(key) + "</th><th>value</th></tr>", rows, "listing");
  };
  return "<section id=\"" + anchor + "-options\">\n" + listing("outside", "Samples left out (not scored), by reason") +
         listing("projection", "The projection's self-check") + listing("options", "Options used") +
         listing("simulation", "Simulation") + "</section>\n";
}

// Whether the runs were scored along one track: the same length and track file name (runs
// on different courses have no best distance or error between them).
bool on_one_track(const std::vector<ReportRun>& runs) {
  const auto track_name = [](const ReportRun& r) {
    const nlohmann::json* t = r.doc.is_object() && r.doc.contains("inputs") ? &r.doc["inputs"] : nullptr;
    return t && t->contains("track") && (*t)["track"].is_string()
               ? std::filesystem::path((*t)["track"].get<std::string>()).filename().string()
               : std::string();
  };
  for (const ReportRun& r : runs) {
    if (std::abs(r.metrics.track_length_mm - runs.front().metrics.track_length_mm) > 1e-6 ||
        track_name(r) != track_name(runs.front())) {
      return false;
    }
  }
  return true;
}

// A column per run over the headline figures; the best of each row marked among the runs
// that completed (an aborted run's errors cover only the part it drove), the distance among
// all; no row marked when the runs were scored along different tracks.
std::string comparison_html(const std::vector<ReportRun>& runs) {
  const bool comparable = on_one_track(runs);
  std::string head = "<tr><th>figure</th>";
  for (const ReportRun& r : runs) head += "<th>" + markup_escape(r.name) + "</th>";
  head += "</tr>";
  std::string rows = "<tr><th>status</th>";
  for (const ReportRun& r : runs) rows += "<td>" + status_badge(r.metrics) + "</td>";
  rows += "</tr>\n";
  for (const MetricInfo& info : headline_metrics()) {
    std::vector<std::optional<double>> v;
    for (const ReportRun& r : runs) v.push_back(info.read(r.metrics));
    if (std::none_of(v.begin(), v.end(), [](const auto& x) { return x.has_value(); })) continue;
    std::optional<double> best;
    std::size_t candidates = 0;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const bool eligible = v[i] && (info.better == Better::higher || runs[i].metrics.status == RunStatus::completed);
      if (!eligible) continue;
      ++candidates;
      if (!best || (info.better == Better::lower ? *v[i] < *best : *v[i] > *best)) best = v[i];
    }
    rows += "<tr><th>" + markup_escape(std::string(info.label)) + " (" + std::string(info.unit) + ")</th>";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const bool is_best = comparable && candidates > 1 && v[i] && best && *v[i] == *best &&
                           (info.better == Better::higher || runs[i].metrics.status == RunStatus::completed);
      const std::string text =
          number_or_dash(v[i], info.path == "distance_mm" ? "%.0f" : "%.2f") + (is_best ? " ★" : "");
      rows += "<td class=\"num" + std::string(is_best ? " best" : "") + "\" data-run=\"" + std::to_string(i) +
              "\" data-path=\"" + std::string(info.path) + "\">" + markup_escape(text) + "</td>";
    }
    rows += "</tr>\n";
  }
  return scroll_table(head, rows, "comparison") +
         (comparable
              ? "<p class=\"note\">★ the best of the row: among the runs that completed (an aborted run's errors cover "
                "only the part it drove); the distance among all.</p>\n"
              : "<p class=\"note\">The runs were scored along different tracks: no row marks a best.</p>\n");
}

std::string run_html(const ReportRun& r, const std::string& anchor, bool with_table1) {
  std::string s = "<section class=\"run\" id=\"" + anchor + "\" data-name=\"" + markup_escape(r.name) + "\">\n<h2>" +
                  markup_escape(r.name) + " " + status_badge(r.metrics) + "</h2>\n" + summary_html(r);
  if (r.checks) s += checks_html(*r.checks, anchor);
  s += "<section id=\"" + anchor + "-figures\"><h3>Figures</h3>\n" + figures_html(r.figures, anchor) +
       notes_html(r.notes) + "</section>\n";
  s += regions_html(r.metrics, anchor);
  if (with_table1) s += table1_html(build_results_table_from_segments({r.metrics}, {r.name}), anchor + "-table1");
  return s + left_out_html(r, anchor) + "</section>\n";
}

std::string videos_html(const std::vector<ReportVideo>& videos) {
  std::string s = "<section id=\"videos\"><h2>Videos</h2>\n";
  for (const ReportVideo& v : videos) {
    const bool embedded = v.src.rfind("data:", 0) == 0;
    s += "<figure><video controls preload=\"none\" src=\"" + markup_escape(v.src) + "\"></video><figcaption>" +
         markup_escape(v.title) +
         (embedded ? ""
                   : " (<a href=\"" + markup_escape(v.src) + "\">" + markup_escape(v.src) + "</a>, beside this page)") +
         "</figcaption></figure>\n";
  }
  return s + "</section>\n";
}

}  // namespace

std::string report_to_html(const Report& report) {
  std::vector<std::string> anchors;
  std::set<std::string> used;
  for (const ReportRun& r : report.runs) {
    std::string a = "run-" + name_slug(r.name);
    for (int k = 2; used.contains(a); ++k) a = "run-" + name_slug(r.name) + "-" + std::to_string(k);
    used.insert(a);
    anchors.push_back(a);
  }
  const bool several = report.runs.size() > 1;
  std::string nav = "<nav><ol>\n";
  if (several) nav += "<li><a href=\"#comparison\">Comparison</a></li>\n";
  for (std::size_t i = 0; i < report.runs.size(); ++i) {
    nav += "<li><a href=\"#" + anchors[i] + "\">" + markup_escape(report.runs[i].name) + "</a> " +
           status_badge(report.runs[i].metrics) + "</li>\n";
  }
  if (!report.videos.empty()) nav += "<li><a href=\"#videos\">Videos</a></li>\n";
  nav += "</ol></nav>\n";

  std::string s =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
      markup_escape(report.title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<header>\n<h1>" +
      markup_escape(report.title) + "</h1>\n<p class=\"note\">Made by magnav report from " +
      std::to_string(report.runs.size()) + (several ? " runs" : " run") +
      "; every figure and number below is read from each run's folder.</p>\n" + nav + "</header>\n<main>\n";
  if (several) {
    std::vector<RunMetrics> metrics;
    std::vector<std::string> names;
    for (const ReportRun& r : report.runs) metrics.push_back(r.metrics), names.push_back(r.name);
    s += "<section id=\"comparison\"><h2>Comparison</h2>\n" + comparison_html(report.runs) +
         table1_html(build_results_table_from_segments(metrics, names), "comparison-table1") + "<h3>Figures</h3>\n" +
         figures_html(report.comparison, "comparison") + notes_html(report.comparison_notes) + "</section>\n";
  }
  for (std::size_t i = 0; i < report.runs.size(); ++i) s += run_html(report.runs[i], anchors[i], !several);
  if (!report.videos.empty()) s += videos_html(report.videos);
  return s + "</main>\n<script>" + kScript + "</script>\n</body>\n</html>\n";
}

}  // namespace magnav
