#include "core/bag_poses.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "core/error.hpp"
#include "core/huge_pages.hpp"
#include "core/mcap_read.hpp"
#include "core/ros2_known_types.hpp"
#include "core/ros2_message.hpp"

namespace magnav {

namespace {

constexpr const char* kPoseTypesRead =
    "nav_msgs/msg/Odometry, geometry_msgs/msg/PoseStamped, geometry_msgs/msg/PoseWithCovarianceStamped (and their "
    "ROS 1 types), or (with its schema in the bag) any message with a field 'pose' of geometry_msgs/Pose or "
    "PoseWithCovariance";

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

// A topic as the pose reader sees it: its definitions (from the bag's schema, else a known
// type's) and its pose paths, or why it has none.
struct PoseTopic {
  std::size_t index;
  const BagTopic* topic;
  ros2::RosVersion ros = ros2::RosVersion::ros2;
  std::optional<ros2::MessageDefs> defs;
  std::optional<PosePaths> pose;
  std::string why_not;
};

std::vector<PoseTopic> pose_topics(const Bag& bag, const std::string& source) {
  std::vector<PoseTopic> out;
  for (std::size_t i = 0; i < bag.topics().size(); ++i) {
    const BagTopic& t = bag.topics()[i];
    const bool ros1 = t.message_encoding == "ros1";
    PoseTopic p{i, &t, ros1 ? ros2::RosVersion::ros1 : ros2::RosVersion::ros2, std::nullopt, std::nullopt, ""};
    // A type known without its schema is ROS 2's (a db3 of Humble carries none).
    const std::string known = ros1 ? "" : ros2::known_type_schema(t.type);
    if (t.message_encoding != "cdr" && !ros1) {
      p.why_not = t.message_encoding + " messages (ROS 2 CDR and ROS 1 messages are read)";
    } else if (!t.schema.empty() && t.schema_encoding != (ros1 ? "ros1msg" : "ros2msg")) {
      p.why_not = "a " + t.schema_encoding + " schema of " + t.message_encoding + " messages";
    } else if (t.schema.empty() && known.empty()) {
      p.why_not = "no schema in the bag, and not a pose type known without one";
    } else {
      try {
        p.defs = ros2::parse_ros2msg(t.type, t.schema.empty() ? known : t.schema, p.ros);
      } catch (const std::logic_error& e) {  // invalid_argument, or a count out of range
        throw InputError(source + ": topic " + t.name + ": its schema " + t.type + " does not parse: " + e.what());
      }
      p.pose = pose_paths(*p.defs);
      if (!p.pose) p.why_not = "no pose";
      if (ros2::normal_type_name(t.type) == "tf2_msgs/TFMessage") {
        p.why_not = "a transform tree: read with `frame` PARENT:CHILD";
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::string topic_list(const std::vector<PoseTopic>& topics, bool poses_only) {
  std::string out;
  for (const PoseTopic& t : topics) {
    if (poses_only && !t.pose) continue;
    out += (out.empty() ? "" : ", ") + t.topic->name + " (" + t.topic->type + ")";
  }
  return out.empty() ? "none" : out;
}

const PoseTopic& chosen_topic(const std::vector<PoseTopic>& topics, const std::string& source,
                              const std::string& topic) {
  const PoseTopic* chosen = nullptr;
  if (!topic.empty()) {
    for (const PoseTopic& t : topics) {
      if (t.topic->name == topic) chosen = &t;
    }
    if (!chosen) throw InputError(source + ": no topic " + topic + "; the bag has " + topic_list(topics, false));
    if (!chosen->pose) {
      const std::string why =
          chosen->why_not == "no pose" ? "carries no pose" : "is not read (" + chosen->why_not + ")";
      throw InputError(source + ": topic " + topic + " (" + chosen->topic->type + ") " + why +
                       "; the pose types read: " + kPoseTypesRead);
    }
    return *chosen;
  }
  for (const PoseTopic& t : topics) {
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
  return *chosen;
}

// An MCAP file as a Bag: its channels with their schemas and counts.
class McapBag : public Bag {
 public:
  McapBag(std::string_view bytes, const std::string& source, Parallelism parallelism, mcap::ReleaseBytes release = {})
      : reader_(bytes, source, std::move(release)), parallelism_(parallelism) {
    const auto spans = reader_.channel_spans();
    for (const auto& [id, ch] : reader_.channels()) {
      BagTopic t;
      t.name = ch.topic;
      t.message_encoding = ch.message_encoding;
      if (const auto s = reader_.schemas().find(ch.schema_id); s != reader_.schemas().end()) {
        t.type = s->second.name;
        t.schema_encoding = s->second.encoding;
        t.schema = s->second.data;
      }
      if (const auto s = spans.find(id); s != spans.end()) {
        t.messages = s->second.messages;
        t.first_ns = s->second.first_ns;
        t.last_ns = s->second.last_ns;
      }
      ids_.push_back(id);
      topics_.push_back(std::move(t));
    }
  }
  const std::vector<BagTopic>& topics() const override { return topics_; }
  void for_each_message(std::size_t topic,
                        const std::function<void(uint64_t, std::span<const uint8_t>)>& each) const override {
    reader_.for_each_message(ids_[topic], each, parallelism_);
  }

 private:
  mcap::Reader reader_;
  Parallelism parallelism_;
  std::vector<uint16_t> ids_;
  std::vector<BagTopic> topics_;
};

}  // namespace

TelemetryTable read_bag_poses(const Bag& bag, const std::string& source, const std::string& topic) {
  const std::vector<PoseTopic> topics = pose_topics(bag, source);
  const PoseTopic& chosen = chosen_topic(topics, source, topic);
  const PosePaths& p = *chosen.pose;
  const ros2::CdrFields fields = [&] {
    try {
      return ros2::CdrFields(*chosen.defs, p.paths, chosen.ros);
    } catch (const std::invalid_argument& e) {  // a pose whose fields are not numbers
      throw InputError(source + ": topic " + chosen.topic->name + ": its type " + chosen.topic->type +
                       " cannot be read as a pose: " + e.what());
    }
  }();
  TelemetryTable t;
  const int ts = t.add_column("t_s"), x = t.add_column("x_mm"), y = t.add_column("y_mm"),
            h = t.add_column("heading_rad");
  t.source_columns = {chosen.topic->name};
  // The bag's count sizes the columns once; a count larger than a few million (a damaged
  // summary's, say) is not trusted with memory, and the columns grow past it as read.
  const std::size_t expected = static_cast<std::size_t>(std::min<uint64_t>(chosen.topic->messages, 1u << 22));
  for (Column<double>& c : t.columns) reserve_with_huge_pages(c, expected);
  std::size_t index = 0;
  double v[8];
  bag.for_each_message(chosen.index, [&](uint64_t log_time_ns, std::span<const uint8_t> data) {
    if (!fields.decode(data, v)) {
      throw InputError(source + ": topic " + chosen.topic->name + ": message " + std::to_string(index) +
                       " is not the CDR of its type " + chosen.topic->type + " (shorter, or not CDR)");
    }
    const double* pos = v + (p.stamped ? 2 : 0);
    const double* q = pos + 2;
    // Seconds as the stamp's two integers say: sec + nanosec / 1e9.
    const double t_s = p.stamped ? v[0] + v[1] / 1e9 : static_cast<double>(log_time_ns) / 1e9;
    const double qx = q[0], qy = q[1], qz = q[2], qw = q[3];
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), qw * qw + qx * qx - qy * qy - qz * qz);
    t.columns[static_cast<std::size_t>(ts)].push_back(t_s);
    t.columns[static_cast<std::size_t>(x)].push_back(pos[0] * 1000.0);
    t.columns[static_cast<std::size_t>(y)].push_back(pos[1] * 1000.0);
    t.columns[static_cast<std::size_t>(h)].push_back(yaw);
    ++index;
  });
  if (t.rows() == 0) throw InputError(source + ": topic " + chosen.topic->name + " has no messages");
  return t;
}

void add_imu_pitch(TelemetryTable& poses, const Bag& bag, const std::string& source, const std::string& imu_topic) {
  const std::vector<PoseTopic> topics = pose_topics(bag, source);
  const PoseTopic* imu = nullptr;
  for (const PoseTopic& t : topics) {
    if (t.topic->name == imu_topic) imu = &t;
  }
  if (!imu) throw InputError(source + ": no topic " + imu_topic + "; the bag has " + topic_list(topics, false));
  const std::string what = source + ": topic " + imu_topic + " (" + imu->topic->type + ")";
  if (!imu->defs || ros2::type_at(*imu->defs, "orientation") != "geometry_msgs/Quaternion" ||
      ros2::type_at(*imu->defs, "header.stamp") != "builtin_interfaces/Time") {
    throw InputError(what + " has no stamped orientation to take a pitch from (sensor_msgs/msg/Imu has)");
  }
  const ros2::CdrFields fields(
      *imu->defs,
      {"header.stamp.sec", "header.stamp.nanosec", "orientation.x", "orientation.y", "orientation.z", "orientation.w"},
      imu->ros);
  std::vector<double> t_imu, pitch;
  double v[6];
  std::size_t index = 0;
  bag.for_each_message(imu->index, [&](uint64_t, std::span<const uint8_t> data) {
    if (!fields.decode(data, v)) {
      throw InputError(what + ": message " + std::to_string(index) + " is shorter than its type");
    }
    ++index;
    const double qx = v[2], qy = v[3], qz = v[4], qw = v[5];
    const double n2 = qx * qx + qy * qy + qz * qz + qw * qw;
    const double s = n2 > 0.0 ? 2.0 * (qw * qy - qz * qx) / n2 : NAN;  // sin(pitch), for any norm
    t_imu.push_back(v[0] + v[1] / 1e9);
    pitch.push_back(std::asin(std::clamp(s, -1.0, 1.0)) * 180.0 / M_PI);
  });
  if (t_imu.empty()) throw InputError(what + " has no messages");
  // The column added first (adding it may move the others), its rows then written.
  const std::size_t at = static_cast<std::size_t>(poses.add_column("pitch_deg"));
  const Column<double>& t = *poses.column(TelemetryColumn::t_s);
  Column<double>& out = poses.columns[at];
  out.clear();
  std::size_t k = 0;  // the IMU's sample at or before t[i], both in time order
  constexpr double kGapS = 1.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    while (k + 1 < t_imu.size() && t_imu[k + 1] <= t[i]) ++k;
    if (t[i] < t_imu.front() || t[i] > t_imu.back()) {
      out.push_back(NAN);
    } else if (k + 1 == t_imu.size() || t_imu[k] == t[i]) {
      out.push_back(pitch[k]);
    } else if (t_imu[k + 1] - t_imu[k] > kGapS) {
      out.push_back(NAN);
    } else {
      const double f = (t[i] - t_imu[k]) / (t_imu[k + 1] - t_imu[k]);
      out.push_back(pitch[k] + f * (pitch[k + 1] - pitch[k]));
    }
  }
  poses.source_columns.push_back(imu_topic);
}

nlohmann::json bag_topics_json(const Bag& bag, const std::string& source) {
  nlohmann::json out = nlohmann::json::array();
  for (const PoseTopic& p : pose_topics(bag, source)) {
    const BagTopic& t = *p.topic;
    const bool any = t.messages > 0;
    out.push_back({{"topic", t.name},
                   {"type", t.type},
                   {"messages", t.messages},
                   {"t_start_s", any ? nlohmann::json(static_cast<double>(t.first_ns) / 1e9) : nullptr},
                   {"t_end_s", any ? nlohmann::json(static_cast<double>(t.last_ns) / 1e9) : nullptr},
                   {"read_by_analyze", p.pose.has_value()},
                   {"why_not", p.why_not}});
  }
  return out;
}

std::unique_ptr<Bag> open_mcap_bag(std::string_view bytes, const std::string& source, Parallelism parallelism,
                                   mcap::ReleaseBytes release) {
  return std::make_unique<McapBag>(bytes, source, parallelism, std::move(release));
}

TelemetryTable read_mcap_poses(std::string_view bytes, const std::string& source, const std::string& topic) {
  return read_bag_poses(McapBag(bytes, source, Parallelism{1}), source, topic);
}

nlohmann::json mcap_topics_json(std::string_view bytes, const std::string& source) {
  return bag_topics_json(McapBag(bytes, source, Parallelism{1}), source);
}

}  // namespace magnav
