#include "core/bag_poses.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

#include "core/error.hpp"
#include "core/huge_pages.hpp"
#include "core/mcap_read.hpp"
#include "core/ros2_message.hpp"

namespace magnav {

namespace {

constexpr const char* kPoseTypesRead =
    "nav_msgs/msg/Odometry, geometry_msgs/msg/PoseStamped, geometry_msgs/msg/PoseWithCovarianceStamped, or any "
    "message with a field 'pose' of geometry_msgs/Pose or PoseWithCovariance";

// The number paths a pose message is read at: stamp (where it has a header), position x, y
// and the orientation's quaternion.
struct PosePaths {
  bool stamped = false;
  std::vector<std::string> paths;
};

std::optional<PosePaths> pose_paths(const ros2::MessageDefs& defs) {
  const std::string pose_type = ros2::type_at(defs, "pose");
  std::string pose;
  if (pose_type == "geometry_msgs/Pose") pose = "pose.";
  if (pose_type == "geometry_msgs/PoseWithCovariance") pose = "pose.pose.";
  if (pose.empty()) return std::nullopt;
  PosePaths p;
  p.stamped = ros2::type_at(defs, "header.stamp") == "builtin_interfaces/Time";
  if (p.stamped) p.paths = {"header.stamp.sec", "header.stamp.nanosec"};
  for (const char* leaf :
       {"position.x", "position.y", "orientation.x", "orientation.y", "orientation.z", "orientation.w"}) {
    p.paths.push_back(pose + leaf);
  }
  return p;
}

struct Topic {
  const mcap::Channel* channel;
  const mcap::Schema* schema;  // null where the channel names none the bag holds
  std::optional<ros2::MessageDefs> defs;
  std::optional<PosePaths> pose;
  std::string why_not;  // where it is no pose topic: why
};

std::vector<Topic> topics_of(const mcap::Reader& bag, const std::string& source) {
  std::vector<Topic> out;
  for (const auto& [id, ch] : bag.channels()) {
    Topic t{&ch, nullptr, std::nullopt, std::nullopt, ""};
    const auto s = bag.schemas().find(ch.schema_id);
    if (s != bag.schemas().end()) t.schema = &s->second;
    if (!t.schema) {
      t.why_not = "no schema";
    } else if (t.schema->encoding != "ros2msg" || ch.message_encoding != "cdr") {
      t.why_not = "a " + t.schema->encoding + " schema of " + ch.message_encoding + " messages (ROS 2 CDR is read)";
    } else {
      try {
        t.defs = ros2::parse_ros2msg(t.schema->name, t.schema->data);
      } catch (const std::invalid_argument& e) {
        throw InputError(source + ": topic " + ch.topic + ": its schema " + t.schema->name +
                         " does not parse: " + e.what());
      }
      t.pose = pose_paths(*t.defs);
      if (!t.pose) t.why_not = "no pose";
    }
    out.push_back(std::move(t));
  }
  return out;
}

std::string topic_list(const std::vector<Topic>& topics, bool poses_only) {
  std::string out;
  for (const Topic& t : topics) {
    if (poses_only && !t.pose) continue;
    out += (out.empty() ? "" : ", ") + t.channel->topic + " (" + (t.schema ? t.schema->name : "?") + ")";
  }
  return out.empty() ? "none" : out;
}

}  // namespace

TelemetryTable read_mcap_poses(std::string_view bytes, const std::string& source, const std::string& topic) {
  const mcap::Reader bag(bytes, source);
  const std::vector<Topic> topics = topics_of(bag, source);
  const Topic* chosen = nullptr;
  if (!topic.empty()) {
    for (const Topic& t : topics) {
      if (t.channel->topic == topic) chosen = &t;
    }
    if (!chosen) throw InputError(source + ": no topic " + topic + "; the bag has " + topic_list(topics, false));
    if (!chosen->pose) {
      const std::string why = chosen->why_not == "no pose" ? "" : " (" + chosen->why_not + ")";
      throw InputError(source + ": topic " + topic + " (" + (chosen->schema ? chosen->schema->name : "?") +
                       ") carries no pose" + why + "; the pose types read: " + kPoseTypesRead);
    }
  } else {
    for (const Topic& t : topics) {
      if (!t.pose) continue;
      if (chosen) {
        throw InputError(source + ": several pose topics: " + topic_list(topics, true) + "; pick one with `topic`");
      }
      chosen = &t;
    }
    if (!chosen) {
      throw InputError(source + ": no topic carries a pose (the bag has " + topic_list(topics, false) +
                       "); the pose types read: " + kPoseTypesRead);
    }
  }
  const PosePaths& p = *chosen->pose;
  const ros2::CdrFields fields(*chosen->defs, p.paths);
  TelemetryTable t;
  const int ts = t.add_column("t_s"), x = t.add_column("x_mm"), y = t.add_column("y_mm"),
            h = t.add_column("heading_rad");
  t.source_columns = {chosen->channel->topic};
  const auto spans = bag.channel_spans();
  const auto span = spans.find(chosen->channel->id);
  if (span != spans.end()) {
    for (Column<double>& c : t.columns) reserve_with_huge_pages(c, span->second.messages);
  }
  std::size_t index = 0;
  double v[8];
  bag.for_each_message(chosen->channel->id, [&](uint64_t log_time_ns, std::span<const uint8_t> data) {
    if (!fields.decode(data, v)) {
      throw InputError(source + ": topic " + chosen->channel->topic + ": message " + std::to_string(index) +
                       " is not the CDR of its type " + chosen->schema->name + " (shorter, or not CDR)");
    }
    const double* q = v + (p.stamped ? 4 : 2);
    // Seconds as the stamp's two integers say: sec + nanosec / 1e9.
    const double t_s = p.stamped ? v[0] + v[1] / 1e9 : static_cast<double>(log_time_ns) / 1e9;
    const double qx = q[0], qy = q[1], qz = q[2], qw = q[3];
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), qw * qw + qx * qx - qy * qy - qz * qz);
    const double* pos = v + (p.stamped ? 2 : 0);
    t.columns[static_cast<std::size_t>(ts)].push_back(t_s);
    t.columns[static_cast<std::size_t>(x)].push_back(pos[0] * 1000.0);
    t.columns[static_cast<std::size_t>(y)].push_back(pos[1] * 1000.0);
    t.columns[static_cast<std::size_t>(h)].push_back(yaw);
    ++index;
  });
  if (t.rows() == 0) throw InputError(source + ": topic " + chosen->channel->topic + " has no messages");
  return t;
}

nlohmann::json mcap_topics_json(std::string_view bytes, const std::string& source) {
  const mcap::Reader bag(bytes, source);
  const auto spans = bag.channel_spans();
  nlohmann::json out = nlohmann::json::array();
  for (const Topic& t : topics_of(bag, source)) {
    const auto s = spans.find(t.channel->id);
    const bool any = s != spans.end() && s->second.messages > 0;
    out.push_back({{"topic", t.channel->topic},
                   {"type", t.schema ? t.schema->name : ""},
                   {"messages", any ? s->second.messages : 0},
                   {"t_start_s", any ? nlohmann::json(static_cast<double>(s->second.first_ns) / 1e9) : nullptr},
                   {"t_end_s", any ? nlohmann::json(static_cast<double>(s->second.last_ns) / 1e9) : nullptr},
                   {"read_by_analyze", t.pose.has_value()},
                   {"why_not", t.why_not}});
  }
  return out;
}

}  // namespace magnav
