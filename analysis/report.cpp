#include "core/format.hpp"
#include "analysis/report.hpp"

#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace magnav {

namespace {

nlohmann::json opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

nlohmann::json stats_json(const ErrorStats& s) {
  return {{"max_abs_mm", opt(s.max_abs_mm)}, {"rmse_mm", opt(s.rmse_mm)},     {"mean_abs_mm", opt(s.mean_abs_mm)},
          {"samples", s.samples},            {"time_s", s.time_s}};
}

nlohmann::json channel_json(const ChannelMetrics& c) {
  nlohmann::json j;
  j["error_channel"] = c.channel;
  nlohmann::json overall = stats_json(c.overall);
  overall["iae_mm_s"] = c.overall.samples ? nlohmann::json(c.overall.iae_mm_s) : nlohmann::json(nullptr);
  j["overall"] = overall;
  nlohmann::json by_kind;
  for (RegionKind k : {RegionKind::straight, RegionKind::turn90, RegionKind::light_zone, RegionKind::curve}) {
    const KindMetrics& km = kind_metrics(c, k);
    nlohmann::json e = stats_json(km.stats);
    if (k == RegionKind::curve) e["steady_state_mm"] = opt(km.steady_state_mm);
    by_kind[region_kind_name(k)] = e;
  }
  j["by_kind"] = by_kind;
  nlohmann::json segs = nlohmann::json::array();
  for (const SegmentMetrics& s : c.segments) {
    nlohmann::json e = stats_json(s.stats);
    e["name"] = s.name;
    e["kind"] = region_kind_name(s.kind);
    e["s_start_mm"] = s.s_start_mm;
    e["s_end_mm"] = s.s_end_mm;
    e["completed"] = s.completed;
    if (s.kind == RegionKind::curve) e["steady_state_mm"] = opt(s.steady_state_mm);
    segs.push_back(e);
  }
  j["segments"] = segs;
  return j;
}

// One table cell in plain text and LaTeX.
struct Cell {
  std::string text, latex;
};

// "±1.8 mm" and "$\\pm 1.8$ mm". Built by append: GCC 12 misreads chained operator+ here
// as an overlapping memcpy (-Wrestrict, GCC bug 105329).
Cell with_unit(const std::string& v, const char* unit_text, const char* unit_latex, bool plus_minus) {
  Cell c;
  c.text.append(plus_minus ? "±" : "").append(v).append(" ").append(unit_text);
  c.latex.append("$").append(plus_minus ? "\\pm " : "").append(v).append("$ ").append(unit_latex);
  return c;
}

const char* ended_label(const RunMetrics& m) { return m.status == RunStatus::fell ? "Fell" : "Track lost (failed)"; }

// A window cell: the number (over what was run) once the run has passed at least one
// window of this kind; the failure where it ended in, or just before, such a window
// without passing any; N/A where it never got there.
Cell window_cell(const RunMetrics& m, const Track& track, RegionKind kind, const std::optional<double>& value,
                 const char* f, const char* unit_text, const char* unit_latex, bool plus_minus) {
  bool any = false, one_done = false, ended_inside = false;
  for (const TrackRegion& r : track.regions) {
    if (r.kind != kind) continue;
    any = true;
    one_done = one_done || m.max_s_mm >= r.s_end_mm - 1e-9;
    ended_inside = ended_inside || (m.distance_mm >= r.s_start_mm - 50.0 && m.distance_mm <= r.s_end_mm);
  }
  if (!any) return {"N/A (no such region)", "N/A (no such region)"};
  bool failed = m.status != RunStatus::completed;
  if (failed && !one_done) {
    if (ended_inside) return {ended_label(m), ended_label(m)};
    return {"N/A (failed prior)", "N/A (failed prior)"};
  }
  if (!value) return {"N/A", "N/A"};
  return with_unit(format(f, *value), unit_text, unit_latex, plus_minus);
}

Cell whole_run_cell(const RunMetrics& m, const std::optional<double>& value, const char* f, const char* unit_text,
                    const char* unit_latex) {
  if (m.status != RunStatus::completed) return {"N/A (incomplete run)", "N/A (incomplete run)"};
  if (!value) return {"N/A", "N/A"};
  return with_unit(format(f, *value), unit_text, unit_latex, false);
}

Cell completion_cell(const RunMetrics& m) {
  std::string d = format("%.0f", m.distance_mm);
  if (m.status == RunStatus::completed) {
    // Completed means the whole track (to within the completion tolerance): say its length.
    const std::string len = format("%.0f", m.track_length_mm);
    return {"Completed (" + len + " mm)", "Completed ($" + len + "$ mm)"};
  }
  if (m.status == RunStatus::fell) return {"Fell at " + d + " mm", "Fell at $" + d + "$ mm"};
  return {"Aborted at " + d + " mm", "Aborted at $" + d + "$ mm"};
}

std::string latex_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&' || c == '%' || c == '$' || c == '#' || c == '_' || c == '{' || c == '}') out += '\\';
    out += c;
  }
  return out;
}

std::string csv_quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

nlohmann::json metrics_to_json(const RunMetrics& m, const RunInputs& in) {
  nlohmann::json j = channel_json(m.primary);
  j["schema_version"] = kMetricsSchemaVersion;
  j["name"] = in.name;
  j["inputs"] = {{"telemetry", in.telemetry}, {"track", in.track}};
  j["status"] = run_status_name(m.status);
  j["status_reason"] = m.status_reason;
  j["distance_mm"] = m.distance_mm;
  j["max_s_mm"] = m.max_s_mm;
  j["track_length_mm"] = m.track_length_mm;
  j["duration_s"] = m.duration_s;
  j["s_source"] = m.s_source;
  j["samples"] = {{"total", m.samples_total}, {"used", m.samples_used}, {"scored", m.samples_scored}};
  j["pitch"] = {{"std_deg", opt(m.pitch_std_deg)}, {"max_abs_deg", opt(m.pitch_max_abs_deg)}, {"source", m.pitch_source}};
  nlohmann::json by_channel;
  by_channel[m.primary.channel] = channel_json(m.primary);
  if (m.other) by_channel[m.other->channel] = channel_json(*m.other);
  for (auto& [k, v] : by_channel.items()) v.erase("segments");
  j["by_channel"] = by_channel;
  return j;
}

namespace {

// A strict reader of the fields metrics_to_json writes; errors name the JSON path.
class MetricsReader {
 public:
  explicit MetricsReader(const std::string& source) : source_(source) {}
  const nlohmann::json& at(const nlohmann::json& j, const char* key, const std::string& path) const {
    if (!j.is_object() || !j.contains(key)) fail(path + "/" + key, "missing");
    return j[key];
  }
  double number(const nlohmann::json& j, const char* key, const std::string& path) const {
    const nlohmann::json& v = at(j, key, path);
    if (!v.is_number()) fail(path + "/" + key, "expected a number");
    return v.get<double>();
  }
  std::optional<double> optional_number(const nlohmann::json& j, const char* key, const std::string& path) const {
    const nlohmann::json& v = at(j, key, path);
    if (v.is_null()) return std::nullopt;
    if (!v.is_number()) fail(path + "/" + key, "expected a number or null");
    return v.get<double>();
  }
  std::size_t count(const nlohmann::json& j, const char* key, const std::string& path) const {
    const nlohmann::json& v = at(j, key, path);
    if (!v.is_number_unsigned()) fail(path + "/" + key, "expected a count");
    return v.get<std::size_t>();
  }
  std::string text(const nlohmann::json& j, const char* key, const std::string& path) const {
    const nlohmann::json& v = at(j, key, path);
    if (!v.is_string()) fail(path + "/" + key, "expected a string");
    return v.get<std::string>();
  }
  [[noreturn]] void fail(const std::string& path, const std::string& why) const {
    throw InputError(source_ + ": " + path + ": " + why);
  }

  ErrorStats stats(const nlohmann::json& j, const std::string& path) const {
    ErrorStats s;
    s.max_abs_mm = optional_number(j, "max_abs_mm", path);
    s.rmse_mm = optional_number(j, "rmse_mm", path);
    s.mean_abs_mm = optional_number(j, "mean_abs_mm", path);
    s.samples = count(j, "samples", path);
    s.time_s = number(j, "time_s", path);
    return s;
  }

  RegionKind kind(const nlohmann::json& j, const std::string& path) const {
    const std::string name = text(j, "kind", path);
    for (RegionKind k : {RegionKind::straight, RegionKind::turn90, RegionKind::light_zone, RegionKind::curve}) {
      if (name == region_kind_name(k)) return k;
    }
    fail(path + "/kind", "unknown region kind \"" + name + "\"");
  }

  // One channel: its overall and per-kind figures, and the segments when present.
  ChannelMetrics channel(const nlohmann::json& j, const std::string& path) const {
    ChannelMetrics c;
    c.channel = text(j, "error_channel", path);
    c.overall = stats(at(j, "overall", path), path + "/overall");
    if (const auto iae = optional_number(at(j, "overall", path), "iae_mm_s", path + "/overall")) c.overall.iae_mm_s = *iae;
    const nlohmann::json& by_kind = at(j, "by_kind", path);
    for (RegionKind k : {RegionKind::straight, RegionKind::turn90, RegionKind::light_zone, RegionKind::curve}) {
      const std::string kp = path + "/by_kind/" + region_kind_name(k);
      const nlohmann::json& e = at(by_kind, region_kind_name(k), path + "/by_kind");
      KindMetrics& km = k == RegionKind::straight ? c.straight : k == RegionKind::turn90 ? c.turn90
                        : k == RegionKind::light_zone ? c.light_zone : c.curve;
      km.stats = stats(e, kp);
      if (k == RegionKind::curve) km.steady_state_mm = optional_number(e, "steady_state_mm", kp);
    }
    if (j.contains("segments")) {
      const nlohmann::json& segs = j["segments"];
      if (!segs.is_array()) fail(path + "/segments", "expected an array");
      for (std::size_t i = 0; i < segs.size(); ++i) {
        const std::string sp = path + "/segments/" + std::to_string(i);
        SegmentMetrics seg;
        seg.name = text(segs[i], "name", sp);
        seg.kind = kind(segs[i], sp);
        seg.s_start_mm = number(segs[i], "s_start_mm", sp);
        seg.s_end_mm = number(segs[i], "s_end_mm", sp);
        const nlohmann::json& done = at(segs[i], "completed", sp);
        if (!done.is_boolean()) fail(sp + "/completed", "expected a boolean");
        seg.completed = done.get<bool>();
        seg.stats = stats(segs[i], sp);
        if (seg.kind == RegionKind::curve) seg.steady_state_mm = optional_number(segs[i], "steady_state_mm", sp);
        c.segments.push_back(seg);
      }
    }
    return c;
  }

 private:
  const std::string& source_;
};

}  // namespace

RunMetrics metrics_from_json(const nlohmann::json& j, const std::string& source, RunInputs* inputs) {
  const MetricsReader r(source);
  if (!j.is_object()) r.fail("/", "expected a metrics object");
  RunMetrics m;
  const std::string status = r.text(j, "status", "");
  const auto parsed = run_status_from_name(status);
  if (!parsed) r.fail("/status", "expected completed, track_lost or fell (got \"" + status + "\")");
  m.status = *parsed;
  m.status_reason = r.text(j, "status_reason", "");
  m.distance_mm = r.number(j, "distance_mm", "");
  m.max_s_mm = r.number(j, "max_s_mm", "");
  m.track_length_mm = r.number(j, "track_length_mm", "");
  m.duration_s = r.number(j, "duration_s", "");
  m.s_source = r.text(j, "s_source", "");
  const nlohmann::json& samples = r.at(j, "samples", "");
  m.samples_total = r.count(samples, "total", "/samples");
  m.samples_used = r.count(samples, "used", "/samples");
  m.samples_scored = r.count(samples, "scored", "/samples");
  const nlohmann::json& pitch = r.at(j, "pitch", "");
  m.pitch_std_deg = r.optional_number(pitch, "std_deg", "/pitch");
  m.pitch_max_abs_deg = r.optional_number(pitch, "max_abs_deg", "/pitch");
  m.pitch_source = r.text(pitch, "source", "/pitch");
  m.primary = r.channel(j, "");
  const nlohmann::json& by_channel = r.at(j, "by_channel", "");
  for (auto it = by_channel.begin(); it != by_channel.end(); ++it) {
    if (it.key() != m.primary.channel) m.other = r.channel(it.value(), "/by_channel/" + it.key());
  }
  if (inputs) {
    inputs->name = r.text(j, "name", "");
    const nlohmann::json& in = r.at(j, "inputs", "");
    inputs->telemetry = r.text(in, "telemetry", "/inputs");
    inputs->track = r.text(in, "track", "/inputs");
  }
  return m;
}

ResultsTable build_results_table(const std::vector<RunMetrics>& runs, const std::vector<std::string>& names,
                                 const Track& track) {
  ResultsTable t;
  t.run_names = names;
  auto row = [&](const std::string& name, const std::string& latex, auto make) {
    t.metric_names.push_back(name);
    t.metric_names_latex.push_back(latex);
    std::vector<std::string> text, tex;
    for (const RunMetrics& m : runs) {
      Cell c = make(m);
      text.push_back(c.text);
      tex.push_back(c.latex);
    }
    t.cells.push_back(text);
    t.cells_latex.push_back(tex);
  };
  row("Max Error: Straightaway", "Max Error: Straightaway", [&](const RunMetrics& m) {
    return window_cell(m, track, RegionKind::straight, m.primary.straight.stats.max_abs_mm, "%.1f", "mm", "mm", true);
  });
  row("Max Error: 90° Turn", "Max Error: 90$^{\\circ}$ Turn", [&](const RunMetrics& m) {
    return window_cell(m, track, RegionKind::turn90, m.primary.turn90.stats.max_abs_mm, "%.1f", "mm", "mm", false);
  });
  row("Max Error: Light Zone", "Max Error: Light Zone", [&](const RunMetrics& m) {
    return window_cell(m, track, RegionKind::light_zone, m.primary.light_zone.stats.max_abs_mm, "%.1f", "mm", "mm", false);
  });
  row("Steady-State Curve Error", "Steady-State Curve Error", [&](const RunMetrics& m) {
    return window_cell(m, track, RegionKind::curve, m.primary.curve.steady_state_mm, "%.1f", "mm", "mm", false);
  });
  row("Overall RMSE", "Overall RMSE", [&](const RunMetrics& m) {
    return whole_run_cell(m, m.primary.overall.rmse_mm, "%.2f", "mm", "mm");
  });
  row("Overall IAE", "Overall IAE", [&](const RunMetrics& m) {
    std::optional<double> iae;
    if (m.primary.overall.samples) iae = m.primary.overall.iae_mm_s;
    return whole_run_cell(m, iae, "%.1f", "mm·s", "mm$\\cdot$s");
  });
  row("Pitch Std. Dev.", "Pitch Std.\\ Dev.", [&](const RunMetrics& m) {
    if (!m.pitch_std_deg) return Cell{"N/A", "N/A"};
    std::string v = format("%.2f", *m.pitch_std_deg);
    return Cell{v + "°", "$" + v + "^{\\circ}$"};
  });
  row("Completion Status", "Completion Status", [](const RunMetrics& m) { return completion_cell(m); });
  return t;
}

std::string table_to_markdown(const ResultsTable& t) {
  std::string s = "| Performance Metric |";
  for (const auto& n : t.run_names) s += " " + n + " |";
  s += "\n|---|";
  for (std::size_t i = 0; i < t.run_names.size(); ++i) s += "---|";
  s += "\n";
  for (std::size_t r = 0; r < t.metric_names.size(); ++r) {
    s += "| " + t.metric_names[r] + " |";
    for (const auto& c : t.cells[r]) s += " " + c + " |";
    s += "\n";
  }
  return s;
}

std::string table_to_csv(const ResultsTable& t) {
  std::string s = "metric";
  for (const auto& n : t.run_names) s.append(",").append(csv_quote(n));
  s += "\n";
  for (std::size_t r = 0; r < t.metric_names.size(); ++r) {
    s += csv_quote(t.metric_names[r]);
    for (const auto& c : t.cells[r]) s.append(",").append(csv_quote(c));
    s += "\n";
  }
  return s;
}

std::string table_to_latex(const ResultsTable& t) {
  std::string cols = "|l|";
  for (std::size_t i = 0; i < t.run_names.size(); ++i) cols += "c|";
  std::string s = "% Generated by magnav analyze; needs no package beyond IEEEtran's defaults.\n";
  s += "\\begin{tabular}{" + cols + "}\n\\hline\n\\textbf{Performance Metric}";
  for (const auto& n : t.run_names) s += " & \\textbf{" + latex_escape(n) + "}";
  s += " \\\\\n\\hline\n";
  for (std::size_t r = 0; r < t.metric_names.size(); ++r) {
    s += t.metric_names_latex[r];
    for (const auto& c : t.cells_latex[r]) s += " & " + c;
    s += " \\\\\n";
  }
  s += "\\hline\n\\end{tabular}\n";
  return s;
}

}  // namespace magnav
