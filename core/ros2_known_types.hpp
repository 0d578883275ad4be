// The ROS 2 pose message types a bag may hold without their schema (a rosbag2 SQLite file
// before Jazzy stores only the type's name): their `ros2msg` definitions, as the ROS 2
// common_interfaces packages (nav_msgs, geometry_msgs, std_msgs, builtin_interfaces)
// declare them.
#pragma once

#include <string>
#include <string_view>

namespace magnav::ros2 {

// The schema text of `type` ("nav_msgs/msg/Odometry"), or "" for a type not known here.
std::string known_type_schema(std::string_view type);

}  // namespace magnav::ros2
