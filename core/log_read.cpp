// Telling a log's format and reading it (log_read.hpp).
#include "core/log_read.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "core/file_bytes.hpp"

namespace magnav {

namespace {

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// The whitespace-separated numbers of a line, or false for a field that is none.
bool numbers_of(std::string_view line, std::vector<double>& out) {
  out.clear();
  for (std::size_t i = 0; i < line.size();) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i == line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !is_space(line[j])) ++j;
    double v = 0.0;
    const char* b = line.data() + i + (line[i] == '+' ? 1 : 0);
    const auto r = std::from_chars(b, line.data() + j, v);
    if (r.ec != std::errc() || r.ptr != line.data() + j) return false;
    out.push_back(v);
    i = j;
  }
  return true;
}

// The first line that is neither blank nor a '#' comment.
std::string_view first_data_line(std::string_view text) {
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t nl = text.find('\n', at);
    const std::string_view line = text.substr(at, nl == std::string_view::npos ? std::string_view::npos : nl - at);
    std::size_t k = 0;
    while (k < line.size() && is_space(line[k])) ++k;
    if (k < line.size() && line[k] != '#') return line;
    if (nl == std::string_view::npos) break;
    at = nl + 1;
  }
  return {};
}

// Eight numbers apart by spaces alone: a TUM pose line.
bool looks_like_tum(std::string_view head) {
  const std::string_view line = first_data_line(head);
  if (line.find_first_of(",;") != std::string_view::npos) return false;
  std::vector<double> v;
  return numbers_of(line, v) && v.size() == 8;
}

[[noreturn]] void refuse_bag(const std::string& path, LogFormat f) {
  throw InputError(path + ": a " + std::string(log_format_name(f)) +
                   ": this version of MagNav does not read bags yet; export the pose topic to a CSV (t_s, x_m, y_m, "
                   "heading_rad) or a TUM file and analyse that");
}

}  // namespace

std::string_view log_format_name(LogFormat f) {
  switch (f) {
    case LogFormat::csv:
      return "telemetry CSV";
    case LogFormat::tum:
      return "TUM trajectory";
    case LogFormat::mcap:
      return "MCAP bag";
    case LogFormat::rosbag2_db3:
      return "rosbag2 SQLite (db3) bag";
    case LogFormat::rosbag2_folder:
      return "rosbag2 folder";
    case LogFormat::ros1_bag:
      return "ROS 1 bag";
  }
  return "log";
}

LogFormat detect_log_format(const std::string& path, std::string_view head) {
  if (starts_with(head, "\x89MCAP0\r\n")) return LogFormat::mcap;
  if (starts_with(head, "#ROSBAG V")) return LogFormat::ros1_bag;
  if (starts_with(head, std::string_view("SQLite format 3\0", 16))) return LogFormat::rosbag2_db3;
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".tum" || looks_like_tum(head)) return LogFormat::tum;
  return LogFormat::csv;
}

TelemetryTable parse_tum_trajectory(std::string_view text, const std::string& source) {
  TelemetryTable t;
  const int ts = t.add_column("t_s"), x = t.add_column("x_mm"), y = t.add_column("y_mm"),
            h = t.add_column("heading_rad");
  t.source_columns = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  std::vector<double> v;
  std::size_t line_no = 0;
  double last_t = -INFINITY;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t nl = text.find('\n', at);
    const std::string_view line = text.substr(at, nl == std::string_view::npos ? std::string_view::npos : nl - at);
    at = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line_no;
    std::size_t k = 0;
    while (k < line.size() && is_space(line[k])) ++k;
    if (k == line.size() || line[k] == '#') continue;
    const std::string where = source + ":" + std::to_string(line_no) + ": ";
    if (!numbers_of(line, v)) throw InputError(where + "a TUM line is eight numbers: timestamp tx ty tz qx qy qz qw");
    if (v.size() != 8)
      throw InputError(where + "expected 8 fields (timestamp tx ty tz qx qy qz qw), got " + std::to_string(v.size()));
    for (double f : v) {
      if (!std::isfinite(f)) throw InputError(where + "a value that is not finite");
    }
    if (v[0] < last_t) throw InputError(where + "time goes backwards (timestamp after an earlier, larger one)");
    last_t = v[0];
    const double qx = v[4], qy = v[5], qz = v[6], qw = v[7];
    // The yaw of the rotation, in a form that holds for a quaternion of any norm.
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), qw * qw + qx * qx - qy * qy - qz * qz);
    t.columns[static_cast<std::size_t>(ts)].push_back(v[0]);
    t.columns[static_cast<std::size_t>(x)].push_back(v[1] * 1000.0);
    t.columns[static_cast<std::size_t>(y)].push_back(v[2] * 1000.0);
    t.columns[static_cast<std::size_t>(h)].push_back(yaw);
  }
  if (t.rows() == 0) throw InputError(source + ": a TUM trajectory with no poses");
  return t;
}

TelemetryTable read_log(const std::string& path, const TelemetryReadOptions& options) {
  if (std::filesystem::is_directory(path)) {
    if (std::filesystem::exists(std::filesystem::path(path) / "metadata.yaml"))
      refuse_bag(path, LogFormat::rosbag2_folder);
    throw InputError(path + ": a folder, not a log file");
  }
  const FileBytes bytes(path);
  const std::string_view text = bytes.view();
  const LogFormat f = detect_log_format(path, text.substr(0, 4096));
  switch (f) {
    case LogFormat::csv:
      return parse_telemetry_csv(text, path, options);
    case LogFormat::tum:
      return parse_tum_trajectory(text, path);
    default:
      refuse_bag(path, f);
  }
}

}  // namespace magnav
