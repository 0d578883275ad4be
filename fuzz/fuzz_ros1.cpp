// Any bytes as a ROS 1 bag: its topics listed and its poses read (the connection's message
// definition parsed, its messages decoded) and a path through its transform tree, or an
// InputError; never a crash, never a read
// past the bytes.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.hpp"
#include "core/ros1_bag.hpp"
#include "core/tf_poses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const auto bag = magnav::open_ros1_bag(bytes, "fuzz.bag");
    magnav::bag_topics_json(*bag, "fuzz.bag");
    try {
      magnav::read_tf_poses(*bag, "fuzz.bag", "map:base_link");  // the transform tree
    } catch (const magnav::InputError&) {
    }
    const magnav::TelemetryTable t = magnav::read_bag_poses(*bag, "fuzz.bag", "");
    if (t.rows() == 0 || t.names.size() != 4) __builtin_trap();
  } catch (const magnav::InputError&) {
  }
  return 0;
}
