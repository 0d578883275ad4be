// One way a log file becomes telemetry columns, whatever wrote it: the format is told from
// the file's first bytes (and its extension where the bytes leave it open), never from a
// flag. Read here: telemetry CSV in its dialects (csv_dialect.hpp) and TUM trajectories
// (`timestamp tx ty tz qx qy qz qw`, metres and seconds, as evo and the TUM RGB-D benchmark
// write them), ROS 2 bags: MCAP, rosbag2 SQLite (db3) and rosbag2 folders of either, and
// ROS 1 bags of format 2.0 (bag_poses.hpp, ros1_bag.hpp).
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/telemetry.hpp"

namespace magnav {

enum class LogFormat { csv, tum, mcap, rosbag2_db3, rosbag2_folder, ros1_bag };

std::string_view log_format_name(LogFormat f);
// The format of the file at `path` whose first bytes are `head`.
LogFormat detect_log_format(const std::string& path, std::string_view head);

// The TUM trajectory in `text`: t_s, x_mm, y_mm and heading_rad (the quaternion's yaw).
// Throws InputError "SOURCE:LINE: what is wrong".
TelemetryTable parse_tum_trajectory(std::string_view text, const std::string& source);

// What `magnav log info` prints: the format, the rows, the time span, each column found and
// whether the analysis reads it (a contract column, in any unit spelling) or leaves it; for
// a bag, each topic with its type, messages and span, and the pose topic's rows (`topic`,
// or the one pose topic) where there is one.
nlohmann::json log_info_json(const std::string& path, const std::string& topic = "");

// The log at `path` read as its format says, into the columns `options` asks for (and the
// format into `format`, where given). Throws InputError naming the file for one it cannot read.
TelemetryTable read_log(const std::string& path, const TelemetryReadOptions& options = {}, LogFormat* format = nullptr);

}  // namespace magnav
