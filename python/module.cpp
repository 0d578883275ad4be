// _magnav: the C++ half of the Python package `magnav` (python/magnav/__init__.py is the
// other). It hands the CLI's own library calls to Python: a track, the analysis of a log
// (a file or columns in memory), a simulated run and the checks. Long calls release the
// GIL; arrays built here are handed to numpy without a copy. A refusal (InputError) is a
// ValueError carrying the CLI's one-line message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/analyze.hpp"
#include "analysis/check_report.hpp"
#include "analysis/deviation.hpp"
#include "analysis/metrics_json.hpp"
#include "analysis/report.hpp"
#include "core/error.hpp"
#include "core/json_reader.hpp"
#include "core/log_read.hpp"
#include "core/option_names.hpp"
#include "core/track_file.hpp"
#include "core/track_json.hpp"
#include "experiments/scoring.hpp"
#include "python/analyze_options.hpp"
#include "reporting/analyze_job.hpp"
#include "sim/simulator.hpp"

namespace py = pybind11;

namespace magnav::python {

namespace {

// A vector's storage handed to numpy: moved to the heap, freed with the array.
template <class T, class A>
py::array_t<T> to_numpy(std::vector<T, A>&& v) {
  auto* heap = new std::vector<T, A>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T, A>*>(p); });
  return py::array_t<T>(static_cast<py::ssize_t>(heap->size()), heap->data(), owner);
}

// A track and the name it was loaded by (recorded in metrics.json as the CLI records it).
struct PyTrack {
  Track track;
  std::string source;
};

PyTrack load_track(const std::string& path, const std::string& options_json) {
  const AnalyzeOptions o = analyze_options_from_json(parse_json_text(options_json, "magnav.Track.load"));
  return {load_track_file(path, o.segments, o.course), path};
}

PyTrack track_from_xy(py::array_t<double, py::array::c_style | py::array::forcecast> xy, const std::string& name,
                      bool closed, const std::string& options_json) {
  if (xy.ndim() != 2 || xy.shape(1) != 2)
    throw InputError("magnav.Track.from_points: expected an (N, 2) array of x, y in mm");
  const AnalyzeOptions o = analyze_options_from_json(parse_json_text(options_json, "magnav.Track.from_points"));
  std::vector<Vec2> pts;
  const auto a = xy.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) pts.push_back({a(i, 0), a(i, 1)});
  CourseOptions course = o.course;
  course.closed = course.closed || closed;
  return {track_from_points(pts, name, "magnav.Track.from_points", o.segments, course), "(points)"};
}

// Closest points for many points at once: s along the line, the signed offset (left
// positive) and the line's heading there.
py::tuple project(const PyTrack& t, py::array_t<double, py::array::c_style | py::array::forcecast> xy) {
  if (xy.ndim() != 2 || xy.shape(1) != 2)
    throw InputError("magnav.Track.project: expected an (N, 2) array of x, y in mm");
  const auto a = xy.unchecked<2>();
  std::vector<double> s(static_cast<std::size_t>(a.shape(0))), e(s.size()), h(s.size());
  {
    py::gil_scoped_release free;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const TrackProjection p =
          project_to_track(t.track, {a(static_cast<py::ssize_t>(i), 0), a(static_cast<py::ssize_t>(i), 1)});
      s[i] = p.s_mm, e[i] = p.lateral_mm, h[i] = p.heading_rad;
    }
  }
  return py::make_tuple(to_numpy(std::move(s)), to_numpy(std::move(e)), to_numpy(std::move(h)));
}

// One analysed run, as the CLI has it before writing: its metrics.json text, regions
// table, deviation rows and Table I.
struct PyAnalysis {
  AnalysedRun run;
  std::string name, metrics_json;
  ResultsTable table;
};

PyAnalysis finish_analysis(AnalysedRun&& r, const PyTrack& t, const std::string& name, const std::string& telemetry) {
  PyAnalysis a;
  a.name = name;
  a.metrics_json = metrics_to_json(r.metrics, {name, telemetry, t.source}).dump(2) + "\n";
  a.table = build_results_table({r.metrics}, {name}, t.track);
  a.run = std::move(r);
  return a;
}

// The options, with what Python never draws left out: the projected points (16 bytes a sample).
AnalyzeOptions options_of(const std::string& options_json) {
  AnalyzeOptions o = analyze_options_from_json(parse_json_text(options_json, "magnav.analyze"));
  o.analysis.align.keep_pose = false;
  return o;
}

// What the aligned samples of a run hold, in bytes: all the memory an analysis keeps that
// grows with the log (the test of analysis in place compares the peak with it).
std::size_t aligned_bytes(const AlignedRun& a) {
  const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(a.t_s) + bytes(a.travel_mm) + bytes(a.place) + bytes(a.s_mm) + bytes(a.lap) + bytes(a.e_mm) +
         bytes(a.e_other_mm) + bytes(a.heading_err_rad) + bytes(a.pitch_deg) + bytes(a.pose_mm) + bytes(a.lost_flag);
}

PyAnalysis analyze_file(const std::string& path, const PyTrack& t, const std::string& options_json,
                        const std::string& name) {
  const AnalyzeOptions o = options_of(options_json);
  AnalysedRun r;
  {
    py::gil_scoped_release free;
    r = analyze_run(AnalysisInput::file(path), t.track, o.analysis);
  }
  return finish_analysis(std::move(r), t, name, path);
}

// Columns by name (the CSV's names and unit suffixes); a float64 array as it is, any other
// converted to float64 (by pybind11, a copy).
PyAnalysis analyze_columns(const std::vector<std::string>& names,
                           const std::vector<py::array_t<double, py::array::c_style | py::array::forcecast>>& arrays,
                           const PyTrack& t, const std::string& options_json, const std::string& name,
                           const std::string& source) {
  const AnalyzeOptions o = options_of(options_json);
  // The arrays read where they lie (a float64 column of a DataFrame is not copied); they
  // stay referenced by `arrays` while the GIL is released.
  TelemetryView view;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (arrays[i].ndim() != 1) throw InputError(source + ": column '" + names[i] + "' is not one-dimensional");
    view.names.push_back(names[i]);
    view.columns.emplace_back(arrays[i].data(), static_cast<std::size_t>(arrays[i].size()));
  }
  AnalysedRun r;
  {
    py::gil_scoped_release free;
    r = analyze_run(AnalysisInput::of_view(std::move(view), source), t.track, o.analysis);
  }
  return finish_analysis(std::move(r), t, name, source);
}

py::dict deviation_of(const PyAnalysis& a) {
  DeviationColumns d = deviation_columns(a.run.aligned, a.run.scored_along);
  py::dict out;
  out["t_s"] = to_numpy(std::move(d.t_s));
  out["lap"] = to_numpy(std::move(d.lap));
  out["s_mm"] = to_numpy(std::move(d.s_mm));
  out["e_mm"] = to_numpy(std::move(d.e_mm));
  out["heading_err_rad"] = to_numpy(std::move(d.heading_err_rad));
  out["region"] = to_numpy(std::move(d.region));
  out["regions"] = d.regions;
  return out;
}

// One simulated run, scored, nothing written unless `out` is given.
py::tuple simulate(const std::string& scenario_json, const std::string& source, std::optional<uint64_t> seed,
                   const std::vector<std::string>& sets, const std::string& out) {
  sim::ScenarioSpec spec = sim::scenario_spec_from_json(parse_json_text(scenario_json, source), source);
  for (const std::string& e : sets) sim::apply_scenario_assignment(spec, e, "`set`");
  sim::Scenario run_sc = sim::compile_scenario(spec);
  if (seed) run_sc.spec.seed = *seed;
  sim::RunResult run;
  experiments::ScoredRun scored;
  {
    py::gil_scoped_release free;
    run = sim::run_scenario(run_sc);
    scored = out.empty() ? experiments::score_run(run, run_sc)
                         : experiments::write_run_folder(out, run, run_sc, nullptr, sets);
  }
  py::dict telemetry;
  for (std::size_t c = 0; c < run.telemetry.names.size(); ++c)
    telemetry[py::str(run.telemetry.names[c])] = to_numpy(std::move(run.telemetry.columns[c]));
  return py::make_tuple(telemetry, experiments::scored_run_to_json(scored).dump(2) + "\n");
}

// A log file's columns as the reader makes them (any format it tells apart, units converted
// to the contract's), by name.
py::dict read_log_columns(const std::string& path, const std::string& topic, const std::string& frame,
                          const std::string& pitch_topic) {
  TelemetryTable t;
  {
    py::gil_scoped_release free;
    TelemetryReadOptions options;
    options.topic = topic;
    options.frame = frame;
    options.pitch_topic = pitch_topic;
    t = read_log(path, options);
  }
  py::dict columns;
  for (std::size_t c = 0; c < t.names.size(); ++c) columns[py::str(t.names[c])] = to_numpy(std::move(t.columns[c]));
  return columns;
}

// The checks of a metrics document against limits and a baseline, as check's reports list them.
py::list check(const std::string& metrics_json, const std::string& limits_json, const std::string& baseline_json,
               double max_pct) {
  const nlohmann::json metrics = parse_json_text(metrics_json, "metrics");
  const std::optional<nlohmann::json> limits =
      limits_json.empty() ? std::nullopt : std::optional(parse_json_text(limits_json, "limits"));
  const std::optional<nlohmann::json> baseline =
      baseline_json.empty() ? std::nullopt : std::optional(parse_json_text(baseline_json, "baseline"));
  const CheckReport r = check_metrics(metrics, "metrics", limits ? &*limits : nullptr, "limits",
                                      baseline ? &*baseline : nullptr, "baseline", max_pct);
  // Each value as metrics.json has it (a number, a status, None), not as the reports print it.
  const auto as_python = [](const nlohmann::json& v) -> py::object {
    if (v.is_number()) return py::float_(v.get<double>());
    if (v.is_string()) return py::str(v.get<std::string>());
    if (v.is_boolean()) return py::bool_(v.get<bool>());
    return py::none();
  };
  py::list rows;
  for (const CheckRecord& c : check_records(r)) {
    py::dict d;
    d["path"] = c.path;
    d["limit"] = c.limit ? py::object(py::str(*c.limit)) : py::none();
    d["value"] = as_python(c.value);
    d["baseline"] = c.compared ? as_python(c.baseline) : py::none();
    d["change_pct"] = c.change_pct ? py::object(py::float_(*c.change_pct)) : py::none();
    d["ok"] = c.ok, d["failure"] = c.failure;
    rows.append(d);
  }
  return rows;
}

}  // namespace

}  // namespace magnav::python

PYBIND11_MODULE(_magnav, m) {
  using namespace magnav;
  using namespace magnav::python;
  m.doc() = "MagNav's C++ library, as the magnav CLI calls it (use the package `magnav`)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, spell_options(e.what(), OptionSpelling::python).c_str());
    }
  });
  py::class_<PyTrack>(m, "Track")
      .def_static("load", &load_track, py::arg("path"), py::arg("options_json") = "{}")
      .def_static("from_xy", &track_from_xy, py::arg("xy"), py::arg("name"), py::arg("closed"),
                  py::arg("options_json") = "{}")
      .def_property_readonly("name", [](const PyTrack& t) { return t.track.name; })
      .def_property_readonly("length_mm", [](const PyTrack& t) { return t.track.length_mm; })
      .def_property_readonly("closed", [](const PyTrack& t) { return t.track.closed; })
      .def_property_readonly("source", [](const PyTrack& t) { return t.source; })
      .def("info_json", [](const PyTrack& t) { return track_info_json(t.track).dump(); })
      .def("project", &project, py::arg("xy"));
  py::class_<PyAnalysis>(m, "Analysis")
      .def_readonly("name", &PyAnalysis::name)
      .def_readonly("metrics_json", &PyAnalysis::metrics_json)
      .def_property_readonly("aligned_bytes", [](const PyAnalysis& a) { return aligned_bytes(a.run.aligned); })
      .def("deviation", &deviation_of)
      .def("table1_markdown", [](const PyAnalysis& a) { return table_to_markdown(a.table); })
      .def("table1_csv", [](const PyAnalysis& a) { return table_to_csv(a.table); })
      .def("table1_latex", [](const PyAnalysis& a) { return table_to_latex(a.table); });
  m.def("analyze_file", &analyze_file, py::arg("path"), py::arg("track"), py::arg("options_json"), py::arg("name"));
  m.def("analyze_columns", &analyze_columns, py::arg("names"), py::arg("arrays"), py::arg("track"),
        py::arg("options_json"), py::arg("name"), py::arg("source"));
  m.def("read_log", &read_log_columns, py::arg("path"), py::arg("topic"), py::arg("frame"), py::arg("pitch_topic"));
  // The declared keywords by group: what analyze and Track.load take (analyze_options.hpp).
  m.def("option_names", [] {
    const auto names = [](auto table) {
      std::vector<std::string> out;
      for (const auto& f : table) out.emplace_back(f.name);
      return out;
    };
    return std::map<std::string, std::vector<std::string>>{{"analyze", names(analysis_option_fields())},
                                                           {"segment", names(segment_rule_fields())},
                                                           {"course", names(course_option_fields())}};
  });
  m.def("simulate", &simulate, py::arg("scenario_json"), py::arg("source"), py::arg("seed"), py::arg("sets"),
        py::arg("out"));
  m.def("check", &check, py::arg("metrics_json"), py::arg("limits_json"), py::arg("baseline_json"),
        py::arg("max_regression_pct"));
}
