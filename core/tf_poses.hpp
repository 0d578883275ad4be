// A frame's path out of a bag's transform tree: the pose of CHILD in PARENT (`frame`
// "PARENT:CHILD", e.g. "map:base_link"), composed through every link between them, from the
// tf2_msgs TFMessage topics (/tf, and /tf_static for links that never move), in the
// telemetry columns t_s, x_mm, y_mm and heading_rad a pose topic gives. ROS 2 (CDR) and
// ROS 1 messages alike; TFMessage's layout is ROS's own (a sequence of
// geometry_msgs/TransformStamped), decoded as it is laid out.
//
// Each /tf message that moves a link of the path gives a pose, at that transform's stamp,
// with the latest transform of every other link (a slow link, such as a localiser's
// map -> odom at 1 Hz, is held between its updates, not interpolated, as tf2 does with the
// newest data). A pose no later than the one before it is left out.
#pragma once

#include <string>

#include "core/bag_poses.hpp"

namespace magnav {

// Throws InputError naming the file: a `frame` that is not PARENT:CHILD, a bag with no
// TFMessage topic, a message that is not the TFMessage it says, a path PARENT to CHILD that
// the tree never holds (with the links it does).
TelemetryTable read_tf_poses(const Bag& bag, const std::string& source, const std::string& frame);

}  // namespace magnav
