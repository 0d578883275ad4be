#include "core/tf_poses.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "core/error.hpp"
#include "core/ros2_message.hpp"

namespace magnav {

namespace {

// A rigid motion in 3D: the rotation as a unit quaternion (x, y, z, w), then the translation.
struct Rigid3 {
  double q[4] = {0, 0, 0, 1};
  double t[3] = {0, 0, 0};
};

// a ∘ b: b expressed in a's frame.
Rigid3 compose(const Rigid3& a, const Rigid3& b) {
  const double ax = a.q[0], ay = a.q[1], az = a.q[2], aw = a.q[3];
  const double bx = b.q[0], by = b.q[1], bz = b.q[2], bw = b.q[3];
  Rigid3 r;
  r.q[0] = aw * bx + ax * bw + ay * bz - az * by;
  r.q[1] = aw * by - ax * bz + ay * bw + az * bx;
  r.q[2] = aw * bz + ax * by - ay * bx + az * bw;
  r.q[3] = aw * bw - ax * bx - ay * by - az * bz;
  // b's translation rotated by a: v + 2 w (u x v) + 2 u x (u x v), u = a's vector part.
  const double* v = b.t;
  const double cx = ay * v[2] - az * v[1], cy = az * v[0] - ax * v[2], cz = ax * v[1] - ay * v[0];
  const double dx = ay * cz - az * cy, dy = az * cx - ax * cz, dz = ax * cy - ay * cx;
  r.t[0] = a.t[0] + v[0] + 2 * (aw * cx + dx);
  r.t[1] = a.t[1] + v[1] + 2 * (aw * cy + dy);
  r.t[2] = a.t[2] + v[2] + 2 * (aw * cz + dz);
  return r;
}

struct Transform {
  std::string parent, child;
  double stamp_s = 0.0;
  Rigid3 motion;
};

// The bytes of one TFMessage, read as ROS 2's CDR (after its 4-byte header, each number
// aligned to its size, either byte order) or ROS 1's (little-endian, packed).
class TfReader {
 public:
  TfReader(std::span<const uint8_t> message, ros2::RosVersion ros) {
    ros1_ = ros == ros2::RosVersion::ros1;
    data_ = message.data(), size_ = message.size();
    if (!ros1_) {
      ok_ = size_ >= 4 && data_[0] == 0 && data_[1] <= 1;
      swap_ = (data_[1] == 1) != (std::endian::native == std::endian::little);
      data_ += 4, size_ = size_ >= 4 ? size_ - 4 : 0;
    } else {
      swap_ = std::endian::native != std::endian::little;
    }
  }
  // The message's transforms, or false for bytes that are not a TFMessage.
  bool read(std::vector<Transform>& out) {
    uint32_t n = 0;
    if (!ok_ || !u32(n)) return false;
    out.clear();
    for (uint32_t k = 0; k < n; ++k) {
      Transform tf;
      uint32_t seq = 0, sec = 0, nsec = 0;
      if (ros1_ && !u32(seq)) return false;
      if (!u32(sec) || !u32(nsec) || !text(tf.parent) || !text(tf.child)) return false;
      // ROS 2's sec is an int32, ROS 1's a uint32.
      tf.stamp_s = (ros1_ ? static_cast<double>(sec) : static_cast<double>(static_cast<int32_t>(sec))) + nsec / 1e9;
      double v[7];
      for (double& x : v) {
        if (!f64(x)) return false;
      }
      tf.motion.t[0] = v[0], tf.motion.t[1] = v[1], tf.motion.t[2] = v[2];
      tf.motion.q[0] = v[3], tf.motion.q[1] = v[4], tf.motion.q[2] = v[5], tf.motion.q[3] = v[6];
      out.push_back(std::move(tf));
      if (out.size() > size_) return false;  // more transforms than bytes: a damaged count
    }
    return true;
  }

 private:
  bool take(std::size_t n, const uint8_t*& p) {
    if (!ros1_) at_ += (n - at_ % n) % n;
    if (at_ > size_ || size_ - at_ < n) return false;
    p = data_ + at_;
    at_ += n;
    return true;
  }
  template <class T>
  bool number(T& v) {
    const uint8_t* p = nullptr;
    if (!take(sizeof(T), p)) return false;
    uint8_t b[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = p[swap_ ? sizeof(T) - 1 - i : i];
    std::memcpy(&v, b, sizeof(T));
    return true;
  }
  bool u32(uint32_t& v) { return number(v); }
  bool f64(double& v) { return number(v); }
  // A string: its length, then its bytes (CDR's end in a NUL, counted in the length).
  bool text(std::string& s) {
    uint32_t n = 0;
    if (!u32(n) || at_ > size_ || size_ - at_ < n) return false;
    s.assign(reinterpret_cast<const char*>(data_ + at_), n);
    at_ += n;
    if (!ros1_ && !s.empty() && s.back() == '\0') s.pop_back();
    return true;
  }
  const uint8_t* data_ = nullptr;
  std::size_t size_ = 0, at_ = 0;
  bool ros1_ = false, swap_ = false, ok_ = true;
};

struct Link {
  std::string parent;
  Rigid3 motion;
};

// The links from `child` up to `parent` (child first), or empty where the tree does not
// join them (yet).
std::vector<const Link*> path_up(const std::map<std::string, Link>& links, const std::string& parent,
                                 const std::string& child) {
  std::vector<const Link*> path;
  std::string at = child;
  for (int depth = 0; depth < 64 && at != parent; ++depth) {
    const auto it = links.find(at);
    if (it == links.end()) return {};
    path.push_back(&it->second);
    at = it->second.parent;
  }
  return at == parent ? path : std::vector<const Link*>{};
}

std::string links_text(const std::map<std::string, Link>& links) {
  std::string out;
  for (const auto& [child, link] : links) out += (out.empty() ? "" : ", ") + link.parent + " -> " + child;
  return out.empty() ? "none" : out;
}

}  // namespace

TelemetryTable read_tf_poses(const Bag& bag, const std::string& source, const std::string& frame) {
  const std::size_t colon = frame.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == frame.size() ||
      frame.find(':', colon + 1) != std::string::npos) {
    throw InputError(source + ": `frame` " + frame + ": expected PARENT:CHILD, e.g. map:base_link");
  }
  const std::string parent = frame.substr(0, colon), child = frame.substr(colon + 1);
  // The TFMessage topics, the static ones first: their links hold from the start.
  std::vector<std::size_t> statics, dynamics;
  for (std::size_t i = 0; i < bag.topics().size(); ++i) {
    const BagTopic& t = bag.topics()[i];
    if (ros2::normal_type_name(t.type) != "tf2_msgs/TFMessage") continue;
    (t.name.ends_with("tf_static") ? statics : dynamics).push_back(i);
  }
  if (statics.empty() && dynamics.empty()) {
    throw InputError(source + ": `frame` reads the transform tree, and the bag has no tf2_msgs/TFMessage topic");
  }
  std::map<std::string, Link> links;
  std::vector<Transform> transforms;
  TelemetryTable t;
  const int ts = t.add_column("t_s"), x = t.add_column("x_mm"), y = t.add_column("y_mm"),
            h = t.add_column("heading_rad");
  double last_s = -INFINITY;
  const auto read_topic = [&](std::size_t topic, bool moving) {
    const BagTopic& tp = bag.topics()[topic];
    const ros2::RosVersion ros = tp.message_encoding == "ros1" ? ros2::RosVersion::ros1 : ros2::RosVersion::ros2;
    std::size_t index = 0;
    bag.for_each_message(topic, [&](uint64_t, std::span<const uint8_t> data) {
      if (!TfReader(data, ros).read(transforms)) {
        throw InputError(source + ": topic " + tp.name + ": message " + std::to_string(index) +
                         " is not the tf2_msgs/TFMessage its type says (shorter, or damaged)");
      }
      ++index;
      for (const Transform& tf : transforms) links[tf.child] = {tf.parent, tf.motion};
      if (!moving) return;
      const std::vector<const Link*> path = path_up(links, parent, child);
      if (path.empty()) return;
      // The newest stamp among this message's transforms on the path.
      double stamp = -INFINITY;
      for (const Transform& tf : transforms) {
        for (const Link* l : path) {
          if (&links.at(tf.child) == l) stamp = std::max(stamp, tf.stamp_s);
        }
      }
      if (!(stamp > last_s)) return;  // moved no link of the path, or not later
      last_s = stamp;
      Rigid3 pose;
      for (auto l = path.rbegin(); l != path.rend(); ++l) pose = compose(pose, (*l)->motion);
      const double qx = pose.q[0], qy = pose.q[1], qz = pose.q[2], qw = pose.q[3];
      t.columns[static_cast<std::size_t>(ts)].push_back(stamp);
      t.columns[static_cast<std::size_t>(x)].push_back(pose.t[0] * 1000.0);
      t.columns[static_cast<std::size_t>(y)].push_back(pose.t[1] * 1000.0);
      t.columns[static_cast<std::size_t>(h)].push_back(
          std::atan2(2.0 * (qw * qz + qx * qy), qw * qw + qx * qx - qy * qy - qz * qz));
    });
  };
  for (const std::size_t s : statics) read_topic(s, false);
  for (const std::size_t d : dynamics) read_topic(d, true);
  if (t.rows() == 0) {
    throw InputError(source + ": `frame` " + frame + ": the transform tree never joins " + parent + " to " + child +
                     " by a moving link (its links: " + links_text(links) + ")");
  }
  t.source_columns = {"tf " + parent + " -> " + child};
  return t;
}

}  // namespace magnav
