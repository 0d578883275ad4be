// An MCAP file (https://mcap.dev/spec, major version 0) read in place: its schemas and
// channels, each channel's message count and time span, and the messages of the channels a
// caller wants, in file order. Chunks are uncompressed, zstd or lz4 (frame format); each
// chunk's CRC is checked where its writer computed one and the chunk is read whole, and the
// data section's where the whole section is read. With a summary (the chunk indexes a
// writer such as rosbag2 or @mcap/core leaves), only the chunks that hold a wanted channel
// are decompressed, and an uncompressed chunk that holds other channels too is read through
// its message index, so a pose topic beside gigabytes of camera images costs what the poses
// cost (where the images share compressed chunks with the poses, those chunks must be
// decompressed whole: the time then follows the file, the memory still the chunk).
//
// A file cut off while it was written (no footer and trailing magic) is refused, with the
// offset where it ends and the `mcap recover` that mends it: a partial read would score a
// run shorter than the one driven without saying so.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/concurrency.hpp"

namespace magnav::mcap {

struct Schema {
  uint16_t id = 0;
  std::string name;      // "nav_msgs/msg/Odometry"
  std::string encoding;  // "ros2msg", "ros1msg", ...
  std::string data;      // the schema's text
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // "cdr", "ros1", ...
};

// What a channel holds: its messages' count and log-time span, ns.
struct ChannelSpan {
  uint64_t messages = 0;
  uint64_t first_ns = 0, last_ns = 0;
  bool timed = false;  // first_ns and last_ns hold a message's time
  void include(uint64_t t_ns) {
    if (!timed || t_ns < first_ns) first_ns = t_ns;
    if (!timed || t_ns > last_ns) last_ns = t_ns;
    timed = true;
  }
};

// Told of a part of the file's bytes that the reader is done with (a chunk whose messages
// were handed out), so that a mapped file's pages can be let go (FileBytes::release).
using ReleaseBytes = std::function<void(std::string_view part)>;

class Reader {
 public:
  // `bytes` must outlive the reader; `source` names the file in messages. Throws
  // InputError for a file that is no whole MCAP.
  Reader(std::string_view bytes, std::string source, ReleaseBytes release = {});

  const std::map<uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<uint16_t, Channel>& channels() const { return channels_; }
  // Each channel's count and span (from the summary's statistics and indexes, or a scan).
  std::map<uint16_t, ChannelSpan> channel_spans() const;

  // Every message of `channel`, in file order: its log time (ns) and its bytes. The bytes
  // live until the callback returns. Where `parallelism` allows, the next chunk is
  // decompressed and checked on a second core while this one's messages are handed out.
  void for_each_message(uint16_t channel,
                        const std::function<void(uint64_t log_time_ns, std::span<const uint8_t> data)>& each,
                        Parallelism parallelism = Parallelism{1}) const;

 private:
  struct ChunkRef {  // a chunk record's place and the channels it holds (from its index)
    uint64_t offset = 0;
    std::map<uint16_t, uint64_t> channels;  // channel -> its message index's offset
    uint64_t region_end = 0;                // the end of its message indexes (which follow it)
    bool uncompressed = false;
  };
  // Each entry of the message index record at `at`: a message's log time (ns) and its
  // offset in its chunk's records, in the index's order.
  void for_each_index_entry(uint64_t at, const std::function<void(uint64_t log_time_ns, uint64_t offset)>& each) const;
  // Tells release_ the chunk's bytes and its indexes' are read.
  void release_region(const ChunkRef& c) const;
  // The messages of `channel` in an uncompressed chunk, read in place through its message
  // index (in file order); the chunk's other messages are not touched.
  void for_each_indexed_message(const ChunkRef& c, uint16_t channel,
                                const std::function<void(std::string_view body)>& each) const;
  void read_summary(uint64_t summary_start);
  void scan_data_section();
  // The records in [at, end) of `records` (a chunk's, decompressed, or the data section).
  // Each record of `records` (a chunk's, decompressed, or the data section) until `each`
  // returns false; offsets count from the file's start (base_offset: the first record's).
  void walk_records(std::string_view records, uint64_t base_offset, bool in_chunk,
                    const std::function<bool(uint8_t op, std::string_view body, uint64_t offset)>& each) const;
  std::string_view data_section() const;
  // The body of the record of opcode `op` at `offset`, which an index points at (`what`).
  std::string_view record_at(uint64_t offset, uint8_t op, const char* what) const;
  // The chunk's records, decompressed into `out` (its memory reused), its CRC checked.
  void decompress_chunk(std::string_view body, uint64_t offset, std::string& out) const;
  // The same into chunk_buffer_ (valid until the next chunk).
  const std::string& decompressed_chunk(std::string_view body, uint64_t offset) const;

  std::string_view bytes_;
  std::string source_;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  std::vector<ChunkRef> chunks_;  // from the summary; empty: scan
  bool indexed_ = false;
  std::map<uint16_t, ChannelSpan> counted_;  // from a scan or the statistics
  ReleaseBytes release_;
  mutable std::string chunk_buffer_;  // one chunk's records at a time: its memory reused (not thread-safe)
};

// The CRC-32 of the spec (ISO-HDLC, zlib's; computed by libdeflate).
uint32_t crc32(std::string_view bytes, uint32_t crc = 0);

}  // namespace magnav::mcap
