// Any bytes as a rosbag2 SQLite bag: its topics listed and its poses read (the known types
// decoded from their CDR), or an InputError; never a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/db3_read.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const magnav::Db3Bag bag(bytes, "fuzz.db3");
    magnav::bag_topics_json(bag, "fuzz.db3");
    const magnav::TelemetryTable t = magnav::read_bag_poses(bag, "fuzz.db3", "");
    if (t.rows() == 0 || t.names.size() != 4) __builtin_trap();
  } catch (const magnav::InputError&) {
  }
  return 0;
}
