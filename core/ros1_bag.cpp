#include "core/ros1_bag.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <set>

#include "core/decompress.hpp"
#include "core/error.hpp"

namespace magnav {

namespace {

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";

enum Op : uint8_t {
  kMessageData = 0x02,
  kBagHeader = 0x03,
  kIndexData = 0x04,
  kChunk = 0x05,
  kChunkInfo = 0x06,
  kConnection = 0x07,
};

template <class T>
T little(std::string_view bytes, std::size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof(T));  // the format is little-endian, as is every host MagNav runs on
  return v;
}

// A ROS time (sec, nsec as two uint32) in ns.
uint64_t time_ns(std::string_view eight) {
  return uint64_t{little<uint32_t>(eight, 0)} * 1000000000u + little<uint32_t>(eight, 4);
}

// One record: its header's fields (name=value, the value binary) and its data, both views
// into the bytes; `end`: the offset after it.
struct Record {
  std::map<std::string_view, std::string_view> fields;
  std::string_view data;
  uint64_t offset = 0, end = 0;
  uint8_t op = 0;
};

// The records of a block of bytes (the file, or a chunk decompressed), each bound-checked,
// with the offsets messages name (`base`: the file offset of the block's first byte, or of
// its chunk).
class Records {
 public:
  Records(std::string_view bytes, const std::string& source, const char* where)
      : bytes_(bytes), source_(source), where_(where) {}

  Record at(uint64_t offset) const {
    Record r;
    r.offset = offset;
    const std::string_view header = block(offset, "header");
    r.fields = header_fields(header, offset, "header");
    const uint64_t data_at = offset + 4 + header.size();
    r.data = block(data_at, "data");
    r.end = data_at + 4 + r.data.size();
    const std::string_view op = field(r, "op", 1);
    r.op = static_cast<uint8_t>(op[0]);
    return r;
  }
  // The fields of a header block (a record's header, or a connection record's data): each a
  // length, then name=value, the value binary.
  std::map<std::string_view, std::string_view> header_fields(std::string_view block, uint64_t offset,
                                                             const char* what) const {
    std::map<std::string_view, std::string_view> fields;
    for (std::size_t p = 0; p < block.size();) {
      if (block.size() - p < 4) fail(offset, std::string("a ") + what + " field's length runs past its " + what);
      const uint32_t n = little<uint32_t>(block, p);
      p += 4;
      if (n > block.size() - p) fail(offset, std::string("a ") + what + " field runs past its " + what);
      const std::string_view field = block.substr(p, n);
      p += n;
      const std::size_t eq = field.find('=');
      if (eq == std::string_view::npos) fail(offset, std::string("a ") + what + " field with no '='");
      fields[field.substr(0, eq)] = field.substr(eq + 1);
    }
    return fields;
  }
  // A field of `r` that must be there, of `size` bytes (0: any).
  std::string_view field(const Record& r, std::string_view name, std::size_t size) const {
    const auto it = r.fields.find(name);
    if (it == r.fields.end()) fail(r.offset, "a record without its '" + std::string(name) + "' field");
    if (size != 0 && it->second.size() != size) {
      fail(r.offset, "a '" + std::string(name) + "' field of " + std::to_string(it->second.size()) + " bytes, not " +
                         std::to_string(size));
    }
    return it->second;
  }
  std::size_t size() const { return bytes_.size(); }
  [[noreturn]] void fail(uint64_t offset, const std::string& why) const {
    throw InputError(source_ + ": " + where_ + "byte " + std::to_string(offset) + ": " + why +
                     " (a damaged ROS 1 bag)");
  }

 private:
  // A length-prefixed block at `offset`.
  std::string_view block(uint64_t offset, const char* what) const {
    if (offset > bytes_.size() || bytes_.size() - offset < 4)
      fail(offset, std::string("a record's ") + what + " length past the end");
    const uint32_t n = little<uint32_t>(bytes_, offset);
    if (n > bytes_.size() - offset - 4) fail(offset, std::string("a record's ") + what + " past the end");
    return bytes_.substr(offset + 4, n);
  }
  std::string_view bytes_;
  const std::string& source_;
  const char* where_;
};

class Ros1Bag : public Bag {
 public:
  Ros1Bag(std::string_view bytes, const std::string& source)
      : bytes_(bytes), source_(source), file_(bytes, source_, "") {
    if (!bytes.starts_with(kMagic)) {
      throw InputError(source_ + (bytes.starts_with("#ROSBAG V")
                                      ? ": a ROS 1 bag of an older format than 2.0 (`rosbag fix` brings it up to date)"
                                      : ": not a ROS 1 bag (its first bytes are not #ROSBAG V2.0)"));
    }
    const Record header = file_.at(kMagic.size());
    if (header.op != kBagHeader) file_.fail(header.offset, "the first record is not the bag's header");
    const uint64_t index_pos = little<uint64_t>(file_.field(header, "index_pos", 8), 0);
    if (index_pos == 0 || index_pos >= bytes.size()) {
      throw InputError(source_ + ": a ROS 1 bag without its index (its recording was cut short?): `rosbag reindex " +
                       source_ + "` writes it");
    }
    // The index: connection records, then one chunk-info record per chunk.
    std::map<uint32_t, BagTopic> connections;
    for (uint64_t at = index_pos; at < bytes.size();) {
      const Record r = file_.at(at);
      if (r.op == kConnection) add_connection(r, connections);
      if (r.op == kChunkInfo) add_chunk(r);
      at = r.end;
    }
    std::sort(chunks_.begin(), chunks_.end(), [](const ChunkRef& a, const ChunkRef& b) { return a.pos < b.pos; });
    // Topics in the order their first connections were made, each with its connections.
    for (const auto& entry : connections) {
      const uint32_t id = entry.first;
      const BagTopic& c = entry.second;
      const auto same =
          std::find_if(topics_.begin(), topics_.end(), [&](const BagTopic& t) { return t.name == c.name; });
      if (same == topics_.end()) {
        topics_.push_back(c);
        topic_connections_.push_back({id});
      } else {
        topic_connections_[static_cast<std::size_t>(same - topics_.begin())].insert(id);
      }
    }
    count_messages();
  }

  const std::vector<BagTopic>& topics() const override { return topics_; }

  void for_each_message(std::size_t topic,
                        const std::function<void(uint64_t, std::span<const uint8_t>)>& each) const override {
    const std::set<uint32_t>& wanted = topic_connections_[topic];
    for (const ChunkRef& chunk : chunks_) {
      if (std::none_of(wanted.begin(), wanted.end(), [&](uint32_t c) { return chunk.counts.contains(c); })) continue;
      const std::string owned = chunk_records(chunk.pos);
      const std::string_view records = owned;
      const std::string where = "the chunk at byte " + std::to_string(chunk.pos) + ": ";
      const Records inside(records, source_, where.c_str());
      for (uint64_t at = 0; at < records.size();) {
        const Record r = inside.at(at);
        if (r.op == kMessageData && wanted.contains(little<uint32_t>(inside.field(r, "conn", 4), 0))) {
          each(time_ns(inside.field(r, "time", 8)), {reinterpret_cast<const uint8_t*>(r.data.data()), r.data.size()});
        }
        at = r.end;
      }
    }
  }

 private:
  struct ChunkRef {
    uint64_t pos = 0;
    std::map<uint32_t, uint32_t> counts;  // connection -> messages in the chunk
  };

  void add_connection(const Record& r, std::map<uint32_t, BagTopic>& connections) const {
    const uint32_t id = little<uint32_t>(file_.field(r, "conn", 4), 0);
    const auto f = file_.header_fields(r.data, r.offset, "connection");
    BagTopic t;
    t.name = std::string(file_.field(r, "topic", 0));
    const auto type = f.find("type"), def = f.find("message_definition");
    if (type == f.end()) file_.fail(r.offset, "a connection without its type");
    t.type = std::string(type->second);
    t.schema_encoding = "ros1msg";
    if (def != f.end()) t.schema = std::string(def->second);
    t.message_encoding = "ros1";
    connections.emplace(id, std::move(t));
  }

  void add_chunk(const Record& r) {
    ChunkRef c;
    c.pos = little<uint64_t>(file_.field(r, "chunk_pos", 8), 0);
    const uint32_t n = little<uint32_t>(file_.field(r, "count", 4), 0);
    if (r.data.size() / 8 < n) file_.fail(r.offset, "a chunk-info record shorter than its count");
    for (uint32_t k = 0; k < n; ++k) c.counts[little<uint32_t>(r.data, 8 * k)] = little<uint32_t>(r.data, 8 * k + 4);
    chunks_.push_back(std::move(c));
  }

  // Each topic's count (the chunk infos') and time span (the index records after each
  // chunk: every message's time, none decompressed).
  void count_messages() {
    std::map<uint32_t, std::size_t> topic_of;
    for (std::size_t i = 0; i < topic_connections_.size(); ++i) {
      for (const uint32_t c : topic_connections_[i]) topic_of[c] = i;
    }
    std::vector<bool> timed(topics_.size(), false);
    for (const ChunkRef& chunk : chunks_) {
      const Record body = file_.at(chunk.pos);
      if (body.op != kChunk) file_.fail(chunk.pos, "the index points at a record that is no chunk");
      uint64_t at = body.end;
      for (std::size_t k = 0; k < chunk.counts.size() && at < bytes_.size(); ++k) {
        const Record index = file_.at(at);
        if (index.op != kIndexData) break;
        const auto topic = topic_of.find(little<uint32_t>(file_.field(index, "conn", 4), 0));
        const uint32_t n = little<uint32_t>(file_.field(index, "count", 4), 0);
        if (index.data.size() / 12 < n) file_.fail(index.offset, "an index record shorter than its count");
        if (topic != topic_of.end()) {
          BagTopic& t = topics_[topic->second];
          t.messages += n;
          for (uint32_t e = 0; e < n; ++e) {
            const uint64_t ns = time_ns(index.data.substr(12 * e, 8));
            if (!timed[topic->second] || ns < t.first_ns) t.first_ns = ns;
            if (!timed[topic->second] || ns > t.last_ns) t.last_ns = ns;
            timed[topic->second] = true;
          }
        }
        at = index.end;
      }
    }
  }

  // The records of the chunk at `pos`, decompressed.
  std::string chunk_records(uint64_t pos) const {
    const Record chunk = file_.at(pos);
    if (chunk.op != kChunk) file_.fail(pos, "the index points at a record that is no chunk");
    const std::string_view compression = file_.field(chunk, "compression", 0);
    const uint32_t size = little<uint32_t>(file_.field(chunk, "size", 4), 0);
    const std::string where = source_ + ": the chunk at byte " + std::to_string(pos) + ": ";
    if (compression == "none") {
      if (chunk.data.size() != size) file_.fail(pos, "an uncompressed chunk whose size is not its data's");
      return std::string(chunk.data);
    }
    if (compression != "bz2" && compression != "lz4") {
      throw InputError(where + "compression '" + std::string(compression) + "' (none, bz2 and lz4 are read)");
    }
    return decompressed(compression, chunk.data, size, where);
  }

  std::string_view bytes_;
  std::string source_;
  Records file_;
  std::vector<ChunkRef> chunks_;
  std::vector<BagTopic> topics_;
  std::vector<std::set<uint32_t>> topic_connections_;
};

}  // namespace

std::unique_ptr<Bag> open_ros1_bag(std::string_view bytes, const std::string& source) {
  return std::make_unique<Ros1Bag>(bytes, source);
}

}  // namespace magnav
