#include "core/ros2_known_types.hpp"

#include "core/ros2_message.hpp"

namespace magnav::ros2 {

namespace {

// Each section as a schema's "MSG:" part holds it; the fields are the interfaces' own (only
// their comments and constants left out, which a reader does not need).
constexpr std::string_view kSeparator =
    "\n================================================================================\n";
constexpr std::string_view kHeader = "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id";
constexpr std::string_view kTime = "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec";
constexpr std::string_view kPose = "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation";
constexpr std::string_view kPoint = "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z";
constexpr std::string_view kQuaternion = "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w";
constexpr std::string_view kPoseWithCovariance =
    "MSG: geometry_msgs/PoseWithCovariance\nPose pose\nfloat64[36] covariance";
constexpr std::string_view kTwistWithCovariance =
    "MSG: geometry_msgs/TwistWithCovariance\nTwist twist\nfloat64[36] covariance";
constexpr std::string_view kTwist = "MSG: geometry_msgs/Twist\nVector3 linear\nVector3 angular";
constexpr std::string_view kVector3 = "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z";

std::string joined(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (std::string_view p : parts) {
    if (!out.empty()) out += kSeparator;
    out += p;
  }
  return out;
}

}  // namespace

std::string known_type_schema(std::string_view type) {
  const std::string t = normal_type_name(type);
  if (t == "nav_msgs/Odometry") {
    return joined(
        {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
         "geometry_msgs/TwistWithCovariance twist",
         kHeader, kTime, kPoseWithCovariance, kPose, kPoint, kQuaternion, kTwistWithCovariance, kTwist, kVector3});
  }
  if (t == "geometry_msgs/PoseStamped") {
    return joined({"std_msgs/Header header\ngeometry_msgs/Pose pose", kHeader, kTime, kPose, kPoint, kQuaternion});
  }
  if (t == "geometry_msgs/PoseWithCovarianceStamped") {
    return joined({"std_msgs/Header header\ngeometry_msgs/PoseWithCovariance pose", kHeader, kTime, kPoseWithCovariance,
                   kPose, kPoint, kQuaternion});
  }
  return "";
}

}  // namespace magnav::ros2
