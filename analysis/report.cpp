#include "analysis/report.hpp"
#include "core/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "core/error.hpp"
#include "core/span.hpp"

namespace magnav {

namespace {

// One table cell in plain text and LaTeX.
struct Cell {
  std::string text, latex;
  bool number = false;  // a figure (with its unit), not words
};

// "±1.8 mm" and "$\\pm 1.8$ mm". Built by append: GCC 12 misreads chained operator+ here
// as an overlapping memcpy (-Wrestrict, GCC bug 105329).
Cell with_unit(const std::string& v, const char* unit_text, const char* unit_latex, bool plus_minus) {
  Cell c;
  c.text.append(plus_minus ? "±" : "").append(v).append(" ").append(unit_text);
  c.latex.append("$").append(plus_minus ? "\\pm " : "").append(v).append("$ ").append(unit_latex);
  c.number = true;
  return c;
}

const char* ended_label(const RunMetrics& m) { return m.status == RunStatus::fell ? "Fell" : "Track lost (failed)"; }

// A window cell: the number (over what was run) once the run has passed at least one
// window of this kind; the failure where it ended in, or just before, such a window
// without passing any; N/A where it never got there.
Cell window_cell(const RunMetrics& m, const std::vector<TrackRegion>& regions, RegionKind kind,
                 const std::optional<double>& value, const char* f, const char* unit_text, const char* unit_latex,
                 bool plus_minus) {
  bool any = false, one_done = false, ended_inside = false;
  for (const TrackRegion& r : regions) {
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
  if (m.status == RunStatus::completed && m.closed) {
    const std::string laps = counted(m.laps_completed, "lap") + ", ";
    return {"Completed (" + laps + d + " mm)", "Completed (" + laps + "$" + d + "$ mm)"};
  }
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

// The table over each column's windows (`regions_of(i)`: the track's, or the run's own).
ResultsTable results_table(const std::vector<RunMetrics>& runs, const std::vector<std::string>& names,
                           const std::function<const std::vector<TrackRegion>&(std::size_t)>& regions_of) {
  ResultsTable t;
  t.run_names = names;
  auto row = [&](const std::string& name, const std::string& latex, const std::string& path, auto make) {
    t.metric_names.push_back(name);
    t.metric_names_latex.push_back(latex);
    t.metric_paths.push_back(path);
    std::vector<std::string> text, tex;
    std::vector<bool> number;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      Cell c = make(runs[i], regions_of(i));
      text.push_back(c.text);
      tex.push_back(c.latex);
      number.push_back(c.number);
    }
    t.cells.push_back(text);
    t.cells_latex.push_back(tex);
    t.cell_is_number.push_back(number);
  };
  using Regions = std::vector<TrackRegion>;
  row("Max Error: Straightaway", "Max Error: Straightaway", "by_kind.straight.max_abs_mm",
      [&](const RunMetrics& m, const Regions& rs) {
        return window_cell(m, rs, RegionKind::straight, m.primary.kind(RegionKind::straight).stats.max_abs_mm, "%.1f",
                           "mm", "mm", true);
      });
  // The turn row: the track's 90-degree turn windows, or on a track segmented from its
  // curvature (which has corners, not turn90 windows) its corners.
  const auto any_of_kind = [&](RegionKind kind) {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const Regions& rs = regions_of(i);
      if (std::any_of(rs.begin(), rs.end(), [&](const TrackRegion& r) { return r.kind == kind; })) return true;
    }
    return false;
  };
  const bool corners = !any_of_kind(RegionKind::turn90) && any_of_kind(RegionKind::corner);
  const RegionKind turn_kind = corners ? RegionKind::corner : RegionKind::turn90;
  row(corners ? "Max Error: Corner" : "Max Error: 90° Turn",
      corners ? "Max Error: Corner" : "Max Error: 90$^{\\circ}$ Turn",
      corners ? "by_kind.corner.max_abs_mm" : "by_kind.turn90.max_abs_mm", [&](const RunMetrics& m, const Regions& rs) {
        return window_cell(m, rs, turn_kind, m.primary.kind(turn_kind).stats.max_abs_mm, "%.1f", "mm", "mm", false);
      });
  row("Max Error: Light Zone", "Max Error: Light Zone", "by_kind.light_zone.max_abs_mm",
      [&](const RunMetrics& m, const Regions& rs) {
        return window_cell(m, rs, RegionKind::light_zone, m.primary.kind(RegionKind::light_zone).stats.max_abs_mm,
                           "%.1f", "mm", "mm", false);
      });
  row("Steady-State Curve Error", "Steady-State Curve Error", "by_kind.curve.steady_state_mm",
      [&](const RunMetrics& m, const Regions& rs) {
        return window_cell(m, rs, RegionKind::curve, m.primary.kind(RegionKind::curve).steady_state_mm, "%.1f", "mm",
                           "mm", false);
      });
  row("Overall RMSE", "Overall RMSE", "overall.rmse_mm", [&](const RunMetrics& m, const Regions&) {
    return whole_run_cell(m, m.primary.overall.rmse_mm, "%.2f", "mm", "mm");
  });
  row("Overall IAE", "Overall IAE", "overall.iae_mm_s", [&](const RunMetrics& m, const Regions&) {
    // A time integral: a log without a clock has none.
    if (m.weighting == Weighting::distance) return Cell{"N/A (no clock)", "N/A (no clock)"};
    std::optional<double> iae;
    if (m.primary.overall.samples) iae = m.primary.overall.abs_integral;
    return whole_run_cell(m, iae, "%.1f", "mm·s", "mm$\\cdot$s");
  });
  row("Pitch Std. Dev.", "Pitch Std.\\ Dev.", "pitch.std_deg", [&](const RunMetrics& m, const Regions&) {
    if (!m.pitch_std_deg) return Cell{"N/A", "N/A"};
    std::string v = format("%.2f", *m.pitch_std_deg);
    return Cell{v + "°", "$" + v + "^{\\circ}$", true};
  });
  row("Completion Status", "Completion Status", "",
      [](const RunMetrics& m, const Regions&) { return completion_cell(m); });
  // Which error the cells above are: a physical measurement or the robot's own estimate.
  row("Error Channel", "Error Channel", "", [](const RunMetrics& m, const Regions&) {
    const std::string c = m.primary.channel == Channel::estimated ? "robot's estimate" : "physical (true)";
    return Cell{c, latex_escape(c)};
  });
  // What RMSE and the means are weighted by: time, or without a clock the distance travelled.
  row("Weighting", "Weighting", "", [](const RunMetrics& m, const Regions&) {
    const std::string w = m.weighting == Weighting::time ? "time" : "distance travelled";
    return Cell{w, w};
  });
  return t;
}

}  // namespace

ResultsTable build_results_table(const std::vector<RunMetrics>& runs, const std::vector<std::string>& names,
                                 const Track& track) {
  return results_table(runs, names, [&](std::size_t) -> const std::vector<TrackRegion>& { return track.regions; });
}

ResultsTable build_results_table_from_segments(const std::vector<RunMetrics>& runs,
                                               const std::vector<std::string>& names) {
  std::vector<std::vector<TrackRegion>> regions(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    for (const SegmentMetrics& seg : runs[i].primary.segments) {
      if (seg.lap <= 1) regions[i].push_back({seg.name, seg.kind, seg.s_start_mm, seg.s_end_mm, seg.shape});
    }
  }
  return results_table(runs, names, [&](std::size_t i) -> const std::vector<TrackRegion>& { return regions[i]; });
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

namespace {

std::string number_or_dash(const std::optional<double>& v, const char* f) {
  return v ? format(f, *v) : std::string("—");
}

// "90° left", "R 250 mm, 60° right": the line's shape over a region, where known.
std::string shape_text(const RegionShape& shape) {
  if (!shape.turn_deg) return "";
  const std::string turn = format("%.0f° ", std::abs(*shape.turn_deg)) + (*shape.turn_deg >= 0.0 ? "left" : "right");
  return shape.radius_mm ? format("R %.0f mm, ", *shape.radius_mm) + turn : turn;
}

}  // namespace

std::vector<RegionRow> region_rows(const RunMetrics& m) {
  std::vector<RegionRow> rows;
  const auto row = [&](const std::string& name, const std::string& kind, const RegionShape& shape,
                       const std::string& lap, std::optional<Span> range, const ErrorStats& s, std::string path) {
    const auto end_text = [](double v) { return format("%.0f", v); };
    rows.push_back({name, kind, shape_text(shape), lap, range ? end_text(range->lo) + "-" + end_text(range->hi) : "",
                    std::to_string(s.samples), number_or_dash(s.max_abs_mm, "%.2f"), number_or_dash(s.rmse_mm, "%.2f"),
                    number_or_dash(s.mean_signed_mm, "%+.2f"), number_or_dash(s.median_abs_mm, "%.2f"),
                    number_or_dash(s.std_mm, "%.2f"), range ? end_text(range->lo) : "",
                    range ? end_text(range->hi) : "", number_or_dash(shape.turn_deg, "%.1f"),
                    number_or_dash(shape.radius_mm, "%.1f"), std::move(path)});
  };
  for (std::size_t i = 0; i < m.primary.segments.size(); ++i) {
    const SegmentMetrics& seg = m.primary.segments[i];
    row(seg.name, region_kind_name(seg.kind), seg.shape, seg.lap >= 0 ? std::to_string(seg.lap) : "",
        Span{seg.s_start_mm, seg.s_end_mm}, seg.stats, "segments." + std::to_string(i));
  }
  for (std::size_t i = 0; i < m.primary.laps.size(); ++i) {
    const LapMetrics& lap = m.primary.laps[i];
    row(lap.complete ? "lap" : "lap (part)", "lap", {}, std::to_string(lap.lap), std::nullopt, lap.stats,
        "laps." + std::to_string(i));
  }
  row("whole run", "", {}, "", std::nullopt, m.primary.overall, "overall");
  return rows;
}

std::string regions_caption(const RunMetrics& m) {
  return std::string("Regions: ") +
         (m.regions_from == RegionSource::curvature ? "found from the track's curvature"
          : m.regions_from == RegionSource::rule    ? "by the track file's region rule"
                                                    : "as the track file lists them") +
         ". RMSE and mean e weighted by " +
         (m.weighting == Weighting::time ? "time (the log's clock)."
                                         : "distance travelled along the line (the log has no clock).");
}

std::string regions_to_markdown(const RunMetrics& m) {
  // Where the regions came from and what RMSE and mean e are weighted by, above the table.
  std::string s = regions_caption(m) + "\n\n";
  s += "| region | kind | shape | lap | s (mm) | samples | max \\|e\\| (mm) | RMSE (mm) | mean e (mm) | median \\|e\\| "
       "(mm) | std e (mm) |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RegionRow& r : region_rows(m)) {
    s += "| " + r.name + " | " + r.kind + " | " + r.shape + " | " + r.lap + " | " + r.s_range + " | " + r.samples +
         " | " + r.max_abs + " | " + r.rmse + " | " + r.mean_signed + " | " + r.median_abs + " | " + r.std + " |\n";
  }
  return s;
}

std::string regions_to_csv(const RunMetrics& m) {
  std::string s =
      "region,kind,lap,s_start_mm,s_end_mm,samples,max_abs_mm,rmse_mm,mean_signed_mm,median_abs_mm,std_mm,turn_deg,"
      "radius_mm\n";
  const auto cell = [](const std::string& v) { return v == "—" ? std::string() : csv_quote(v); };
  for (const RegionRow& r : region_rows(m)) {
    s += cell(r.name) + "," + cell(r.kind) + "," + cell(r.lap) + "," + cell(r.s_start_mm) + "," + cell(r.s_end_mm) +
         "," + cell(r.samples) + "," + cell(r.max_abs) + "," + cell(r.rmse) + "," + cell(r.mean_signed) + "," +
         cell(r.median_abs) + "," + cell(r.std) + "," + cell(r.turn_deg) + "," + cell(r.radius_mm) + "\n";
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
