// A robot's path out of a ROS 2 MCAP bag: the pose topic (named, or the one topic whose
// messages carry a pose) decoded from the schema the bag holds, into the telemetry columns
// t_s, x_mm, y_mm and heading_rad that a TUM file or a CSV gives. A message type carries a
// pose when it has a field `pose` of geometry_msgs/Pose (geometry_msgs/msg/PoseStamped) or
// of geometry_msgs/PoseWithCovariance (nav_msgs/msg/Odometry,
// geometry_msgs/msg/PoseWithCovarianceStamped), so a robot's own stamped pose type is read
// too. Its time is header.stamp where it has a header, else the bag's log time; its heading
// the orientation's yaw.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/telemetry.hpp"

namespace magnav {

// Throws InputError naming the file (and the topic) for a bag it cannot read a path from:
// no such topic (with those there are), none or several pose topics (with the list), a
// schema that does not parse, a message shorter than its type, a bag with no messages.
TelemetryTable read_mcap_poses(std::string_view bytes, const std::string& source, const std::string& topic);

// Each topic of the bag: its type, messages, time span (s) and whether analyze reads it.
nlohmann::json mcap_topics_json(std::string_view bytes, const std::string& source);

}  // namespace magnav
