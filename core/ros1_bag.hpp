// A ROS 1 bag (format 2.0, what rosbag record and python3-rosbag write) read in place, as a
// Bag (bag_poses.hpp): its connections grouped by topic, with each one's message definition
// (the schema the pose reader decodes by), and a topic's messages in file order. The index
// at the end of the file (connection and chunk-info records, and the index records after
// each chunk) gives the counts and times, and says which chunks hold a topic: only those are
// decompressed (none, bz2 or lz4), so a pose topic beside gigabytes of camera images costs
// what the poses cost.
//
// A bag without its index (a recording cut short) is refused with the `rosbag reindex` that
// mends it, as a truncated MCAP is: a partial read would score a shorter run than the one
// driven without saying so.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "core/bag_poses.hpp"

namespace magnav {

// The bag in `bytes` (which must outlive it); `source` names it in messages. Throws
// InputError for bytes that are no whole, indexed ROS 1 bag of format 2.0.
std::unique_ptr<Bag> open_ros1_bag(std::string_view bytes, const std::string& source);

}  // namespace magnav
