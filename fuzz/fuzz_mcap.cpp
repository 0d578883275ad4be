// Any bytes as an MCAP bag: its topics listed and its poses read (the schema parsed, the
// CDR decoded) and a path through its transform tree, or an InputError; never a crash,
// never a read past the bytes.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/bag_poses.hpp"
#include "core/error.hpp"
#include "core/tf_poses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    magnav::mcap_topics_json(bytes, "fuzz.mcap");
  } catch (const magnav::InputError&) {
  }
  try {
    magnav::read_tf_poses(*magnav::open_mcap_bag(bytes, "fuzz.mcap"), "fuzz.mcap", "map:base_link");
  } catch (const magnav::InputError&) {
  }
  try {
    const magnav::TelemetryTable t = magnav::read_mcap_poses(bytes, "fuzz.mcap", "");
    if (t.rows() == 0 || t.names.size() != 4) __builtin_trap();
  } catch (const magnav::InputError&) {
  }
  return 0;
}
