#include "analysis/align.hpp"

#include "analysis/align_pass.hpp"
#include "analysis/plausibility.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <future>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/huge_pages.hpp"
#include "core/option_names.hpp"
#include "core/stats.hpp"

namespace magnav {

const char* placement_name(Placement p) {
  switch (p) {
    case Placement::on_track:
      return "on_track";
    case Placement::before_start:
      return "before_start";
    case Placement::after_end:
      return "after_end";
    case Placement::off_line:
      return "off_line";
    case Placement::against_heading:
      return "against_heading";
    case Placement::no_position:
      return "no_position";
    case Placement::too_fast:
      return "too_fast";
  }
  return "on_track";
}

const char* weighting_name(Weighting w) { return w == Weighting::time ? "time" : "distance"; }
const char* heading_point_name(HeadingPoint p) { return p == HeadingPoint::axle ? "axle" : "sensor"; }

namespace {

using align_detail::AlignmentPass;
using align_detail::Columns;
using align_detail::RowSpan;

[[noreturn]] void refuse(const std::string& source, const std::string& why) { throw InputError(source + ": " + why); }

// Whether n values from v (none: nullptr) hold one that is not missing.
bool has_a_value(const double* v, std::size_t n) {
  return v && std::any_of(v, v + n, [](double x) { return std::isfinite(x); });
}

// A column, or nullptr when the log has none or only missing values in it.
const double* column_with_data(const TelemetryView& t, TelemetryColumn c) {
  return has_a_value(t.column(c), t.rows()) ? t.column(c) : nullptr;
}

double median_step_s(const double* t, std::size_t first, std::size_t last) {
  if (last - first < 2) return 0.0;
  std::vector<double> d;
  reserve_with_huge_pages(d, last - first - 1);
  for (std::size_t i = first + 1; i < last; ++i) d.push_back(t[i] - t[i - 1]);
  return median_of(std::move(d));
}

// Whether the median (the upper one, median_in_place's) of the values reaches `at_least`,
// without a copy to select in: the sorted values' element k = n / 2 does exactly when at
// most k values lie below. A million-row log's check then costs one pass, not 8 MB.
template <class Value>
bool median_at_least(std::size_t n, double at_least, Value value) {
  std::size_t below = 0;
  for (std::size_t i = 0; i < n; ++i) below += value(i) < at_least;
  return below <= n / 2;
}

constexpr TelemetryColumn kAlignedColumns[] = {
    TelemetryColumn::t_s,       TelemetryColumn::e_true_mm,      TelemetryColumn::e_est_mm,
    TelemetryColumn::sx_mm,     TelemetryColumn::sy_mm,          TelemetryColumn::x_mm,
    TelemetryColumn::y_mm,      TelemetryColumn::heading_rad,    TelemetryColumn::s_odom_mm,
    TelemetryColumn::line_lost, TelemetryColumn::pitch_true_deg, TelemetryColumn::pitch_deg};

Columns columns_of(const TelemetryView& log) {
  // Each lookup below is of a column in kAlignedColumns (analyze parses no others).
  Columns c{};
  c.t = log.column(TelemetryColumn::t_s);
  c.e_true = column_with_data(log, TelemetryColumn::e_true_mm);
  c.e_est = column_with_data(log, TelemetryColumn::e_est_mm);
  c.x = column_with_data(log, TelemetryColumn::sx_mm);
  c.y = column_with_data(log, TelemetryColumn::sy_mm);
  const double* axle_x = column_with_data(log, TelemetryColumn::x_mm);
  const double* axle_y = column_with_data(log, TelemetryColumn::y_mm);
  if (!axle_x || !axle_y) axle_x = axle_y = nullptr;
  if (!c.x || !c.y) {
    c.x = axle_x, c.y = axle_y;
    c.pose_is_axle = c.x != nullptr;
  } else {
    c.axle_x = axle_x, c.axle_y = axle_y;
  }
  if (!c.x || !c.y) c.x = c.y = nullptr;
  c.heading = column_with_data(log, TelemetryColumn::heading_rad);
  c.s_odom = column_with_data(log, TelemetryColumn::s_odom_mm);
  c.lost = log.column(TelemetryColumn::line_lost);
  c.pitch = column_with_data(log, TelemetryColumn::pitch_true_deg);
  c.pitch_source = c.pitch ? "pitch_true_deg" : "";
  if (!c.pitch) {
    c.pitch = column_with_data(log, TelemetryColumn::pitch_deg);
    c.pitch_source = c.pitch ? "pitch_deg" : "";
  }
  return c;
}

}  // namespace

std::span<const TelemetryColumn> aligned_telemetry_columns() { return kAlignedColumns; }

std::vector<TelemetryReadOptions::Preference> aligned_telemetry_preferences() {
  // The choices columns_of makes, in the reader's terms.
  using C = TelemetryColumn;
  return {{C::x_mm, {C::sx_mm, C::sy_mm}, {C::heading_rad}},
          {C::y_mm, {C::sx_mm, C::sy_mm}, {C::heading_rad}},
          {C::pitch_deg, {C::pitch_true_deg}},
          {C::s_odom_mm, {C::sx_mm, C::sy_mm}},
          {C::s_odom_mm, {C::x_mm, C::y_mm}},
          {C::e_true_mm, {C::sx_mm, C::sy_mm}},
          {C::e_true_mm, {C::x_mm, C::y_mm}}};
}

bool column_has_values(const TelemetryTable& log, TelemetryColumn c) {
  const Column<double>* v = log.column(c);
  return v && has_a_value(v->data(), v->size());
}

namespace {

// Which channel the run is scored on (the option, the columns there are) and where its
// pitch and position come from; a log that has none of what is asked is refused.
void choose_channel(AlignedRun& run, const Columns& c, ErrorChannel option, double lead_mm, const std::string& source,
                    const std::string& found) {
  const auto lack = [&](const std::string& why) { refuse(source, why + " (" + found + ")"); };
  const bool has_pose = c.has_pose();
  const bool truth_available = has_pose || c.e_true;
  bool use_truth = false;
  switch (option) {
    case ErrorChannel::automatic:
      use_truth = truth_available;
      break;
    case ErrorChannel::truth:
      if (!truth_available) lack("no ground truth: the true channel needs a pose (x_mm, y_mm) or e_true_mm");
      use_truth = true;
      break;
    case ErrorChannel::estimated:
      if (!c.e_est) lack("no e_est_mm column: the estimated channel needs it");
      break;
  }
  if (!use_truth && !c.e_est) lack("no error channel: need a pose (x_mm, y_mm), e_true_mm or e_est_mm");
  run.channel = use_truth ? Channel::truth : Channel::estimated;
  if (use_truth && c.e_est) run.other_channel = Channel::estimated;
  if (!use_truth && truth_available) run.other_channel = Channel::truth;
  run.pitch_source = c.pitch_source;
  run.s_source = has_pose ? "pose" : "s_odom_mm";
  if (c.pose_is_axle && lead_mm > 0.0 && !c.heading) {
    refuse(source,
           "the sensor lead (sensor_lead_mm) places the sensor ahead of the axle's pose along heading_rad, "
           "which the log lacks: give the sensor's pose (sx_mm, sy_mm) or the heading");
  }
  if (!has_pose && !c.s_odom) lack("no position: need x_mm/y_mm (or sx_mm/sy_mm) or s_odom_mm");
}

// The rows within [t_start, t_end] (without a clock, all of them); refused when too few,
// spanning no time, or stepping like a clock in milliseconds.
RowSpan rows_to_align(const double* t, bool timed, std::size_t n_all, const AlignOptions& opt,
                      const std::string& source) {
  RowSpan rows;
  rows.n_all = n_all;
  rows.first = timed ? static_cast<std::size_t>(std::lower_bound(t, t + n_all, opt.t_start_s) - t) : 0;
  rows.last = timed ? static_cast<std::size_t>(std::upper_bound(t, t + n_all, opt.t_end_s) - t) : n_all;
  const std::size_t n = rows.size(), first = rows.first, last = rows.last;
  if (n < 10) refuse(source, "too few samples (" + std::to_string(n) + "; need at least 10)");
  if (timed && !(t[last - 1] - t[first] > 0.0)) refuse(source, "t_s does not increase: the log spans no time");
  // A line follower's log steps a few to a hundred milliseconds; half a second or more is
  // a clock in another unit written into t_s.
  if (timed && median_at_least(last - first - 1, 0.5, [&](std::size_t k) { return t[first + k + 1] - t[first + k]; })) {
    refuse(source, format("t_s steps a median %g s: is the clock in milliseconds? name the column t_ms",
                          median_step_s(t, first, last)));
  }
  return rows;
}

// The options a course sets where its user did not: the distance gate, 200 mm (13 widths
// of the paper's 15 mm strip), or the line's own width where that is wider (a road's: a
// car anywhere on it is on it).
AlignOptions with_course_defaults(const AlignOptions& given, const Track& track) {
  AlignOptions o = given;
  if (o.gate_distance_mm <= 0.0) o.gate_distance_mm = std::max(kDistanceGateMm, track.line_width_mm);
  return o;
}

// The log aligned onto the track: its channel chosen, its rows trimmed, every sample
// placed and projected (align_pass.hpp), the result checked for plausibility.
// `donor`: the same table as `log`, when the caller is done with it: its time and pitch
// columns are moved into the run instead of copied (when no rows are trimmed).
AlignedRun align_columns(const TelemetryView& log, TelemetryTable* donor, const Track& track, const AlignOptions& given,
                         const std::string& source) {
  const AlignOptions opt = with_course_defaults(given, track);
  const Columns c = columns_of(log);
  // A log without a clock (sampled by distance) is weighted by the distance travelled.
  const bool timed = c.t != nullptr;
  if (!timed && (std::isfinite(opt.t_start_s) || std::isfinite(opt.t_end_s))) {
    refuse(source, "`t_start`/`t_end` need a clock, and this log has none (no t_s or t_ms): leave them out");
  }
  AlignedRun run;
  run.weighting = timed ? Weighting::time : Weighting::distance;
  run.total_samples = log.rows();
  run.closed = track.closed;
  run.lap_length_mm = track.length_mm;
  run.options = opt;
  // A header with columns the alignment reads but no row under it (a log whose columns
  // are none of those is refused below for what it lacks).
  if (log.rows() == 0 && !log.columns.empty()) refuse(source, "no rows after the header: the log is empty");
  choose_channel(run, c, opt.channel, opt.sensor_lead_mm, source, found_columns_text(log.source_columns, log.names));

  // Without a clock, every row at no time (NaN).
  std::vector<double> no_clock;
  if (!timed) no_clock.assign(log.rows(), std::numeric_limits<double>::quiet_NaN());
  const double* t = timed ? c.t : no_clock.data();
  const RowSpan rows = rows_to_align(t, timed, log.rows(), opt, source);
  run.trimmed_samples = rows.n_all - rows.size();

  // A whole log given away: its time and pitch columns are the run's as they are.
  const auto take = [&](const double* column, Column<double>& into) {
    if (!donor || !column || rows.size() != rows.n_all) return false;
    for (Column<double>& v : donor->columns) {  // the donor's column the view points into
      if (v.data() == column) {
        into = std::move(v);
        return true;
      }
    }
    return false;
  };
  const bool took_t = take(c.t, run.t_s), took_pitch = take(c.pitch, run.pitch_deg);
  AlignmentPass(c, track, opt, source, rows, took_t ? run.t_s.data() : t, took_t, took_pitch, run).align_and_tally();
  align_detail::refuse_implausible_run(run, c, track, rows, source);
  return run;
}

}  // namespace

AlignedRun align_telemetry(const TelemetryTable& log, const Track& track, const AlignOptions& opt,
                           const std::string& source) {
  return align_columns(TelemetryView::of(log), nullptr, track, opt, source);
}

AlignedRun align_telemetry(TelemetryTable&& log, const Track& track, const AlignOptions& opt,
                           const std::string& source) {
  return align_columns(TelemetryView::of(log), &log, track, opt, source);
}

AlignedRun align_telemetry(const TelemetryView& log, const Track& track, const AlignOptions& opt,
                           const std::string& source) {
  return align_columns(log, nullptr, track, opt, source);
}

}  // namespace magnav
