// Telemetry CSV: one header row naming the columns (units in the names), then one row of
// numbers per sample. The simulator writes it every balance tick; a real robot's serial
// log has the same format with fewer columns, and its own names and units: a column's
// unit is read from its suffix and converted to the contract's (t_ms -> t_s, x_m -> x_mm,
// heading_deg -> heading_rad, pitch_rad -> pitch_deg, ...), and other names can be mapped
// onto the contract's. Reading is header-driven: optional columns may be absent, extra
// columns are kept (or skipped), an empty or NaN cell of an optional column is a missing
// value (NaN in the table), and every problem is reported as "FILE:LINE:COL: what is wrong".
#pragma once

#include "core/concurrency.hpp"

#include "core/huge_pages.hpp"

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace magnav {

// The columns of the contract (docs/formats.md, "Telemetry CSV"), the one list every reader and
// writer uses. Required: a position (a pose or s_odom_mm) and an error channel (a pose,
// e_true_mm or e_est_mm); t_s unless the log is sampled by distance (the analysis then
// weights by distance; TelemetryReadOptions::require_time). line_lost (0/1, the robot's own
// lost flag) and steps_lost (full steps the motors slipped, simulation only) are
// MagNav's additions.
enum class TelemetryColumn : int {
  t_s,
  s_odom_mm,
  x_mm,
  y_mm,
  heading_rad,
  sx_mm,
  sy_mm,
  pitch_deg,
  e_est_mm,
  line_state,
  e_true_mm,
  pitch_true_deg,
  v_left_sps,
  v_right_sps,
  lux,
  line_lost,
  steps_lost,
};
inline constexpr std::size_t kTelemetryColumnCount = 17;
inline constexpr std::array<std::string_view, kTelemetryColumnCount> kTelemetryColumns = {
    "t_s",        "s_odom_mm",   "x_mm",     "y_mm",       "heading_rad", "sx_mm",
    "sy_mm",      "pitch_deg",   "e_est_mm", "line_state", "e_true_mm",   "pitch_true_deg",
    "v_left_sps", "v_right_sps", "lux",      "line_lost",  "steps_lost"};

constexpr std::string_view telemetry_column_name(TelemetryColumn c) {
  return kTelemetryColumns[static_cast<std::size_t>(c)];
}

// Column-major samples: columns[c][row].
struct TelemetryTable {
  std::vector<std::string> names;
  std::vector<Column<double>> columns;
  // Every column the source had, as it named them (kept or not): for a message that says
  // what was found when a column is missing.
  std::vector<std::string> source_columns;

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  // Index of a column, or -1 when the log does not have it.
  int find(std::string_view name) const;
  const Column<double>* column(std::string_view name) const;
  const Column<double>* column(TelemetryColumn c) const { return column(telemetry_column_name(c)); }
  bool has(std::string_view name) const { return find(name) >= 0; }
  // Adds an empty column (or returns the existing one) and returns its index.
  int add_column(std::string_view name);
};

// Columns by name over memory held elsewhere (a TelemetryTable's, or a Python caller's
// arrays): what the alignment reads, so that a log in memory is analysed where it lies.
struct TelemetryView {
  std::vector<std::string> names;
  std::vector<std::span<const double>> columns;
  std::vector<std::string> source_columns;  // as TelemetryTable's (empty: the names)
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  int find(std::string_view name) const;
  // The column's values, or nullptr when the log does not have it.
  const double* column(TelemetryColumn c) const;
  static TelemetryView of(const TelemetryTable& t);
};

// A contract column logged in another unit, named by its suffix.
struct TelemetryUnitVariant {
  std::string_view name;   // as logged: "x_m"
  TelemetryColumn column;  // what it becomes: x_mm
  double scale;            // contract value = logged value * scale
};
std::span<const TelemetryUnitVariant> telemetry_unit_variants();

struct TelemetryReadOptions {
  bool keep_extra_columns = true;  // columns outside the contract: keep, or skip unparsed
  Parallelism parallelism;         // whether a big log's two halves are parsed on two cores
  // NEW=OLD pairs: the log's column OLD is read as NEW (a contract name, with any unit
  // suffix, e.g. {"x_m", "odom.x"}). A missing OLD is an error.
  std::vector<std::pair<std::string, std::string>> renames;
  bool require_time = true;  // false: a table of points (a track as a CSV of x, y)
  // A bag's pose topic ("/odom"); "": the one topic whose messages carry a pose.
  std::string topic;
  // A bag's transform-tree path "PARENT:CHILD" (tf_poses.hpp), read instead of a pose topic.
  std::string frame;
  // A bag's IMU topic whose orientation's pitch becomes pitch_deg (add_imu_pitch); "": none.
  std::string pitch_topic;
  // Non-empty: only these contract columns (in any unit spelling) are parsed; every other
  // column is skipped unparsed, extra columns too (a reader that needs a few of many).
  std::vector<TelemetryColumn> columns;
  // Of those, columns left unparsed when the header has others that stand in for them:
  // `column` is skipped when every one of `instead` is in the header (after renames, in
  // any unit spelling) and none of `unless` is. A reader that prefers the sensor's pose to
  // the axle's parses one (unless a heading makes the axle's pose the point it is taken at).
  struct Preference {
    TelemetryColumn column;
    std::vector<TelemetryColumn> instead;
    std::vector<TelemetryColumn> unless = {};
  };
  std::vector<Preference> skip_when_present;

  // Only the contract's columns, parsed; the rest skipped unparsed.
  static TelemetryReadOptions contract_only() {
    TelemetryReadOptions o;
    o.keep_extra_columns = false;
    return o;
  }
};

TelemetryTable parse_telemetry_csv(std::string_view text, const std::string& source_name,
                                   const TelemetryReadOptions& options = {});
TelemetryTable read_telemetry_csv(const std::string& path, const TelemetryReadOptions& options = {});
// Columns in memory (a Python caller's) made what the CSV reader makes of the same header:
// NEW=OLD renames applied (a missing OLD is an error), every column the same length, a
// column logged in another unit converted to the contract's (x_m -> x_mm) into `converted`,
// which the view then points into; every other column is left where it lies.
void normalise_telemetry_view(TelemetryView& v, const std::vector<std::pair<std::string, std::string>>& renames,
                              const std::string& source, std::vector<std::vector<double>>& converted);

// "found t_s, x, y": the columns a source had, for a refusal that names one it lacks.
std::string found_columns_text(const std::vector<std::string>& source_columns, const std::vector<std::string>& names);

// Shortest decimal text that reads back to the same double, so write -> read is exact.
void append_csv_number(std::string& out, double v);
// The same text at dst, in at most 32 bytes; returns its end.
char* write_csv_number(char* dst, double v);
// v rounded to its nearest decimal of four or six places, trailing zeros dropped (a value
// rounded to zero is "0"), for derived quantities whose full 17 digits say nothing (an
// error of 1.234567890123 mm is not known to a femtometre); beyond 1e11 (four places) or
// 1e9 (six), or not finite, the shortest round-trip text. At most 32 bytes at dst.
enum class RoundedDecimals { four, six };
char* write_csv_number_rounded(char* dst, double v, RoundedDecimals decimals);
std::string format_telemetry_csv(const TelemetryTable& table);
// Atomic: the file appears complete or not at all.
void write_telemetry_csv(const std::string& path, const TelemetryTable& table);

}  // namespace magnav
