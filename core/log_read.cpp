// Telling a log's format and reading it (log_read.hpp).
#include "core/log_read.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "core/bag_poses.hpp"
#include "core/csv_scan.hpp"
#include "core/db3_read.hpp"
#include "core/error.hpp"
#include "core/file_bytes.hpp"
#include "core/huge_pages.hpp"
#include "core/ros1_bag.hpp"
#include "core/text_lines.hpp"
#include "core/tf_poses.hpp"

namespace magnav {

namespace {

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// The whitespace-separated numbers of a line into out[], at most kMaxFields of them:
// their count, or -1 for a field that is no number. Read in place, nothing allocated (a
// trajectory is a million lines).
constexpr int kMaxFields = 16;
int numbers_of(std::string_view line, double* out) {
  int n = 0;
  for (std::size_t i = 0; i < line.size();) {
    while (i < line.size() && text::is_space(line[i])) ++i;
    if (i == line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !text::is_space(line[j])) ++j;
    double v = 0.0;
    // Clinger's fast path for a plain decimal (the same double), from_chars for the rest.
    if (csv_scan::parse_plain_number(line.data() + i, line.data() + j, v) != line.data() + j) {
      const auto r = std::from_chars(line.data() + i + (line[i] == '+' ? 1 : 0), line.data() + j, v);
      if (r.ec != std::errc() || r.ptr != line.data() + j) return -1;
    }
    if (n < kMaxFields) out[n] = v;
    ++n;
    i = j;
  }
  return n;
}

// The first line that is neither blank nor a '#' comment.
std::string_view first_data_line(std::string_view text) {
  text::LineScanner lines(text);
  while (const auto l = lines.next()) {
    if (!text::is_blank_or_comment(l->text)) return l->text;
  }
  return {};
}

// Eight numbers apart by spaces alone: a TUM pose line.
bool looks_like_tum(std::string_view head) {
  const std::string_view line = first_data_line(head);
  if (line.find_first_of(",;") != std::string_view::npos) return false;
  double v[kMaxFields];
  return numbers_of(line, v) == 8;
}

// A rosbag2 folder's bag file: the one .mcap or .db3 beside its metadata.yaml.
std::string folder_bag(const std::string& folder) {
  std::vector<std::string> found;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".db3" || ext == ".mcap") found.push_back(e.path().string());
  }
  if (found.empty()) {
    throw InputError(folder + ": a rosbag2 folder with no .mcap or .db3 file beside its metadata.yaml");
  }
  if (found.size() > 1) {
    throw InputError(folder + ": a rosbag2 folder split into " + std::to_string(found.size()) +
                     " files; give one of them, or `ros2 bag convert` them into one");
  }
  return found.front();
}

// A log that is no bag given a topic or a frame: they pick nothing there, which is said.
void refuse_topic_outside_bag(const std::string& path, const TelemetryReadOptions& options, LogFormat f) {
  if (!options.topic.empty()) {
    throw InputError(path + ": `topic` picks a bag's pose topic, and this is a " + std::string(log_format_name(f)));
  }
  if (!options.frame.empty()) {
    throw InputError(path + ": `frame` picks a path through a bag's transform tree, and this is a " +
                     std::string(log_format_name(f)));
  }
  if (!options.pitch_topic.empty()) {
    throw InputError(path + ": `pitch_topic` picks a bag's IMU topic, and this is a " +
                     std::string(log_format_name(f)));
  }
}

// A bag's poses: its pose topic's, or with `frame` its transform tree's; with
// `pitch_topic`, the IMU's pitch at each.
TelemetryTable bag_poses(const Bag& bag, const std::string& path, const TelemetryReadOptions& options) {
  if (!options.frame.empty() && !options.topic.empty()) {
    throw InputError(path + ": `topic` and `frame` both given: a pose topic, or a path through /tf, not both");
  }
  TelemetryTable t =
      options.frame.empty() ? read_bag_poses(bag, path, options.topic) : read_tf_poses(bag, path, options.frame);
  if (!options.pitch_topic.empty()) add_imu_pitch(t, bag, path, options.pitch_topic);
  return t;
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
  const std::size_t bound = csv_scan::count_newlines(text) + 1;  // the lines: a bound on the poses
  for (Column<double>& c : t.columns) reserve_with_huge_pages(c, bound);
  double v[kMaxFields];
  double last_t = -INFINITY;
  text::LineScanner lines(text);
  while (const auto l = lines.next()) {
    const std::string_view line = l->text;
    if (text::is_blank_or_comment(line)) continue;
    const auto fail = [&](const std::string& what) {
      throw InputError(source + ":" + std::to_string(l->number) + ": " + what);
    };
    const int fields = numbers_of(line, v);
    if (fields < 0) fail("a TUM line is eight numbers: timestamp tx ty tz qx qy qz qw");
    if (fields != 8) fail("expected 8 fields (timestamp tx ty tz qx qy qz qw), got " + std::to_string(fields));
    for (int k = 0; k < 8; ++k) {
      if (!std::isfinite(v[k])) fail("a value that is not finite");
    }
    if (v[0] < last_t) fail("time goes backwards (timestamp after an earlier, larger one)");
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

TelemetryTable read_log(const std::string& path, const TelemetryReadOptions& options, LogFormat* format) {
  if (std::filesystem::is_directory(path)) {
    if (!std::filesystem::exists(std::filesystem::path(path) / "metadata.yaml")) {
      throw InputError(path + ": a folder, not a log file (a rosbag2 folder holds a metadata.yaml)");
    }
    if (format) *format = LogFormat::rosbag2_folder;
    return read_log(folder_bag(path), options);
  }
  const FileBytes bytes(path);
  const std::string_view text = bytes.view();
  const LogFormat f = detect_log_format(path, text.substr(0, 4096));
  if (format) *format = f;
  switch (f) {
    case LogFormat::csv:
      refuse_topic_outside_bag(path, options, f);
      return parse_telemetry_csv(text, path, options);
    case LogFormat::tum:
      refuse_topic_outside_bag(path, options, f);
      return parse_tum_trajectory(text, path);
    case LogFormat::mcap:
      // Each chunk's pages let go once read: a bag of camera frames beside the poses
      // costs memory by the chunk, not by the file.
      return bag_poses(
          *open_mcap_bag(text, path, options.parallelism, [&bytes](std::string_view part) { bytes.release(part); }),
          path, options);
    case LogFormat::rosbag2_db3:
      return bag_poses(Db3Bag(path), path, options);
    case LogFormat::ros1_bag:
      return bag_poses(*open_ros1_bag(text, path), path, options);
    case LogFormat::rosbag2_folder:
      break;  // a folder is no file's format
  }
  throw std::logic_error("read_log: a format with no reader");
}

nlohmann::json log_info_json(const std::string& path, const std::string& topic) {
  nlohmann::json j;
  j["file"] = path;
  const bool folder = std::filesystem::is_directory(path);
  const std::string file =
      folder && std::filesystem::exists(std::filesystem::path(path) / "metadata.yaml") ? folder_bag(path) : path;
  std::optional<TelemetryTable> read;
  if (!folder || file != path) {
    const FileBytes bytes(file);
    const LogFormat f = detect_log_format(file, bytes.view().substr(0, 4096));
    if (f == LogFormat::mcap || f == LogFormat::rosbag2_db3 || f == LogFormat::ros1_bag) {
      // A bag, opened once: its topics first, each said read or not; its pose topic's rows
      // after, where it has one (or `topic` names one).
      const std::unique_ptr<Bag> bag = f == LogFormat::mcap       ? open_mcap_bag(bytes.view(), file)
                                       : f == LogFormat::ros1_bag ? open_ros1_bag(bytes.view(), file)
                                                                  : std::make_unique<Db3Bag>(file);
      j["format"] = log_format_name(folder ? LogFormat::rosbag2_folder : f);
      j["topics"] = bag_topics_json(*bag, file);
      std::size_t poses = 0;
      for (const nlohmann::json& t : j["topics"]) {
        poses += t["read_by_analyze"].get<bool>() && t["messages"].get<uint64_t>() > 0;
      }
      if (poses != 1 && topic.empty()) return j;  // analyze would ask for `topic`
      read = read_bag_poses(*bag, file, topic);
    }
  }
  if (!read) {
    LogFormat f = LogFormat::csv;
    TelemetryReadOptions every_column;
    every_column.require_time = false;  // a log sampled by distance, or a course of points
    every_column.topic = topic;
    read = read_log(path, every_column, &f);
    j["format"] = log_format_name(f);
  }
  const TelemetryTable& t = *read;
  j["rows"] = t.rows();
  const Column<double>* time = t.column(TelemetryColumn::t_s);
  if (time && !time->empty()) {
    j["t_start_s"] = time->front();
    j["t_end_s"] = time->back();
  } else {
    j["t_start_s"] = nullptr;
    j["t_end_s"] = nullptr;
  }
  // Each column as the source named it, what the reader made of it, and whether analyze reads it.
  nlohmann::json columns = nlohmann::json::array();
  const bool as_found = t.source_columns.size() == t.names.size();  // a CSV's: one name per column
  for (std::size_t i = 0; i < t.names.size(); ++i) {
    const std::string& name = t.names[i];
    const bool contract =
        std::find(kTelemetryColumns.begin(), kTelemetryColumns.end(), name) != kTelemetryColumns.end();
    columns.push_back(
        {{"name", as_found ? t.source_columns[i] : name}, {"read_as", name}, {"read_by_analyze", contract}});
  }
  j["columns"] = columns;
  return j;
}

}  // namespace magnav
