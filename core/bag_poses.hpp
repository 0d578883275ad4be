// A robot's path out of a ROS 2 MCAP bag: the pose topic (named, or the one topic whose
// messages carry a pose) decoded from the schema the bag holds, into the telemetry columns
// t_s, x_mm, y_mm and heading_rad that a TUM file or a CSV gives. A message type carries a
// pose when it has a field `pose` of geometry_msgs/Pose (geometry_msgs/msg/PoseStamped) or
// of geometry_msgs/PoseWithCovariance (nav_msgs/msg/Odometry,
// geometry_msgs/msg/PoseWithCovarianceStamped), so a robot's own stamped pose type is read
// too. Its time is header.stamp where it has a header, else the bag's log time; its heading
// the orientation's yaw.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/concurrency.hpp"
#include "core/mcap_read.hpp"
#include "core/telemetry.hpp"

namespace magnav {

// A bag's topic as its reader lists it: name, type, the schema it carries (`ros2msg` text,
// or "" where the bag carries none, as a db3 of Humble), and its messages' count and span.
struct BagTopic {
  std::string name, type;  // "/odom", "nav_msgs/msg/Odometry"
  std::string schema_encoding, schema;
  std::string message_encoding;  // "cdr"
  uint64_t messages = 0, first_ns = 0, last_ns = 0;
};

// What the pose reader needs of a bag, whatever its container (an MCAP file, a rosbag2
// SQLite file): its topics, and one topic's messages in order with their log times (ns).
class Bag {
 public:
  virtual ~Bag() = default;
  virtual const std::vector<BagTopic>& topics() const = 0;
  virtual void for_each_message(
      std::size_t topic, const std::function<void(uint64_t log_time_ns, std::span<const uint8_t>)>& each) const = 0;
};

// Throws InputError naming the file (and the topic) for a bag it cannot read a path from:
// no such topic (with those there are), none or several pose topics (with the list), a
// schema that does not parse, a type it has no definition of, a message shorter than its
// type, a pose topic with no messages.
TelemetryTable read_bag_poses(const Bag& bag, const std::string& source, const std::string& topic);
// The pitch of an IMU topic (sensor_msgs/msg/Imu, or any type with `orientation` of
// geometry_msgs/Quaternion and a header) added to `poses` as pitch_deg: the orientation's
// rotation about its y axis (REP 103: x forward, y left; the nose-down angle), in degrees,
// interpolated linearly at each pose's t_s between the IMU's stamps (NaN outside its span,
// or across a gap of more than a second). Throws InputError naming the file and topic: no
// such topic (with those there are), a type with no orientation, an IMU with no messages.
void add_imu_pitch(TelemetryTable& poses, const Bag& bag, const std::string& source, const std::string& imu_topic);
// Each topic of the bag: its type, messages, time span (s) and whether analyze reads it.
nlohmann::json bag_topics_json(const Bag& bag, const std::string& source);

// The MCAP file in `bytes` (which must outlive it) as a Bag; `parallelism`: whether its
// chunks are decompressed on a second core while the first hands out messages; `release`
// hears of each chunk read (mcap::ReleaseBytes).
std::unique_ptr<Bag> open_mcap_bag(std::string_view bytes, const std::string& source,
                                   Parallelism parallelism = Parallelism{1}, mcap::ReleaseBytes release = {});
// read_bag_poses and bag_topics_json of an MCAP file's bytes.
TelemetryTable read_mcap_poses(std::string_view bytes, const std::string& source, const std::string& topic);
nlohmann::json mcap_topics_json(std::string_view bytes, const std::string& source);

}  // namespace magnav
