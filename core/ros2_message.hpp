// ROS messages as a bag carries them: the type's definition from its schema text (`ros2msg`,
// or a ROS 1 connection's `message_definition`: the type's fields, then each type it uses
// after a line of '=' and "MSG: pkg/Type"), and the values at a few field paths of a
// message serialised as CDR (XCDR1, either byte order: what rosbag2 writes with Fast DDS or
// Cyclone DDS) or as ROS 1 writes it (little-endian, packed). Any message type whose schema
// the bag holds can be read; nothing here knows a type by name.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace magnav::ros2 {

struct FieldDef {
  std::string type;  // a primitive ("float64", "string") or a message, as "pkg/Type"
  std::string name;
  enum class Array { none, fixed, bounded, sequence } array = Array::none;
  uint32_t length = 0;  // fixed: the count; bounded: the bound
};

struct MessageDefs {
  std::string root;  // "nav_msgs/Odometry"
  std::map<std::string, std::vector<FieldDef>> types;
};

// "nav_msgs/msg/Odometry" -> "nav_msgs/Odometry".
std::string normal_type_name(std::string_view name);

// Which ROS a definition and its messages are of: ROS 2 (CDR) or ROS 1, whose definitions
// use the built-in `time` and `duration` (read as builtin_interfaces/Time and Duration, with
// ROS 1's 32-bit fields: a stamp's path is header.stamp.sec and .nanosec in both).
enum class RosVersion : uint8_t { ros2, ros1 };

// The definitions of `root_type` (e.g. "nav_msgs/msg/Odometry") from its schema. Throws
// std::invalid_argument saying what does not parse (the caller names the file and topic).
MessageDefs parse_ros2msg(std::string_view root_type, std::string_view text, RosVersion ros = RosVersion::ros2);

// The type at a dotted field path of the root ("pose.pose" -> "geometry_msgs/Pose"), or ""
// where there is no such field. A path does not pass through arrays.
std::string type_at(const MessageDefs& defs, std::string_view path);

// A number's type in CDR.
enum class CdrNumber : uint8_t { f64, f32, i64, u64, i32, u32, i16, u16, i8, u8 };

// Reads the numbers at a few field paths of the root type out of a CDR message, walking
// every field before them (strings and sequences have their lengths in the data).
class CdrFields {
 public:
  // Throws std::invalid_argument for a path that is no number field of the type. `ros`:
  // the messages' serialisation (ROS 2's CDR, or ROS 1's).
  CdrFields(const MessageDefs& defs, const std::vector<std::string>& paths, RosVersion ros = RosVersion::ros2);
  // The values, in the paths' order, into `out`; false for a message that is not of its
  // serialisation (no CDR header) or is shorter than its type says up to its last wanted
  // field (the fields after it are not walked).
  bool decode(std::span<const uint8_t> message, double* out) const;

 private:
  struct Node {
    enum class Kind { number, text, message, fixed_array, sequence } kind = Kind::number;
    CdrNumber number = CdrNumber::f64;  // number: its type, decided once, not by name per message
    uint8_t size = 0;                   // number: its bytes
    int slot = -1;                      // number: where its value goes, -1: not wanted
    uint32_t count = 0;                 // fixed_array
    std::vector<Node> children;         // message: its fields; arrays: one element
  };
  static Node compile(const MessageDefs& defs, const FieldDef& field, const std::string& path,
                      const std::vector<std::string>& paths, std::vector<bool>& found, int depth);
  Node root_;
  RosVersion ros_ = RosVersion::ros2;
  std::size_t wanted_ = 0;  // the paths: the walk stops once it has read them all
};

}  // namespace magnav::ros2
