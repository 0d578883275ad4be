#include "core/mcap_read.hpp"

#include <algorithm>
#include <cstring>
#include <future>

#include <libdeflate.h>

#include "core/decompress.hpp"
#include "core/error.hpp"

namespace magnav::mcap {

namespace {

constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);

enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kDataEnd = 0x0F,
};

// The footer record: opcode, length, and its 20 bytes of fields.
constexpr std::size_t kFooterRecord = 1 + 8 + 8 + 8 + 4;

std::string byte_at(uint64_t at) { return "byte " + std::to_string(at); }

// Little-endian fields of one record's body, each read checked against the body's end.
class Fields {
 public:
  Fields(std::string_view body, const std::string& source, uint64_t offset, const char* record)
      : body_(body), source_(source), offset_(offset), record_(record) {}
  template <class T>
  T number() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, body_.data() + at_, sizeof(T));  // MCAP is little-endian, as are x86 and ARM
    at_ += sizeof(T);
    return v;
  }
  std::string_view bytes(uint64_t n) {
    need(n);
    const std::string_view v = body_.substr(at_, n);
    at_ += n;
    return v;
  }
  std::string text() { return std::string(bytes(number<uint32_t>())); }
  std::string_view rest() { return bytes(body_.size() - at_); }
  // A map<uint16, uint64> (its byte length first): a chunk index's or statistics' counts.
  std::map<uint16_t, uint64_t> id_map() {
    Fields m(bytes(number<uint32_t>()), source_, offset_, record_);
    std::map<uint16_t, uint64_t> out;
    while (!m.done()) {
      const uint16_t id = m.number<uint16_t>();
      out[id] = m.number<uint64_t>();
    }
    return out;
  }
  bool done() const { return at_ == body_.size(); }

 private:
  void need(uint64_t n) const {
    if (n > body_.size() - at_) {
      throw InputError(source_ + ": " + byte_at(offset_) + ": a " + record_ +
                       " record shorter than its fields (a damaged file)");
    }
  }
  std::string_view body_;
  const std::string& source_;
  uint64_t offset_;
  const char* record_;
  std::size_t at_ = 0;
};

Schema schema_of(Fields f) {
  Schema s;
  s.id = f.number<uint16_t>();
  s.name = f.text();
  s.encoding = f.text();
  s.data = f.text();
  return s;
}

Channel channel_of(Fields f) {
  Channel c;
  c.id = f.number<uint16_t>();
  c.schema_id = f.number<uint16_t>();
  c.topic = f.text();
  c.message_encoding = f.text();
  return c;
}

}  // namespace

uint32_t crc32(std::string_view bytes, uint32_t crc) {
  // libdeflate's: the same CRC, carry-less multiplication where the processor has it, over
  // twice zlib's speed (a million Odometry messages are 750 MB of chunk records to check).
  return libdeflate_crc32(crc, bytes.data(), bytes.size());
}

Reader::Reader(std::string_view bytes, std::string source, ReleaseBytes release)
    : bytes_(bytes), source_(std::move(source)), release_(std::move(release)) {
  if (!bytes_.starts_with(kMagic))
    throw InputError(source_ + ": not an MCAP file (its first bytes are not MCAP's magic)");
  // The footer record before the trailing magic.
  if (bytes_.size() < kMagic.size() * 2 + kFooterRecord || !bytes_.ends_with(kMagic) ||
      static_cast<uint8_t>(bytes_[bytes_.size() - kMagic.size() - kFooterRecord]) != kFooter) {
    throw InputError(source_ + ": truncated: the MCAP ends at " + byte_at(bytes_.size()) +
                     " without its footer (the recording was cut off); `mcap recover` rewrites what is whole");
  }
  Fields footer(bytes_.substr(bytes_.size() - kMagic.size() - kFooterRecord + 9, kFooterRecord - 9), source_,
                bytes_.size() - kMagic.size() - kFooterRecord, "footer");
  const uint64_t summary_start = footer.number<uint64_t>();
  footer.number<uint64_t>();  // summary offset section
  const uint32_t summary_crc = footer.number<uint32_t>();
  if (summary_start != 0) {
    if (summary_start >= bytes_.size()) throw InputError(source_ + ": the footer points past the file's end");
    if (summary_crc != 0) {
      // The summary's CRC runs over it and the footer up to the CRC itself.
      const std::string_view covered = bytes_.substr(summary_start, bytes_.size() - kMagic.size() - 4 - summary_start);
      if (crc32(covered) != summary_crc)
        throw InputError(source_ + ": the summary's CRC does not match (a damaged file)");
    }
    read_summary(summary_start);
  }
  if (!indexed_) scan_data_section();
}

void Reader::walk_records(std::string_view records, uint64_t base_offset, bool in_chunk,
                          const std::function<bool(uint8_t op, std::string_view body, uint64_t offset)>& each) const {
  std::size_t at = 0;
  while (at < records.size()) {
    const uint64_t offset = base_offset + at;
    if (records.size() - at < 9) {
      throw InputError(source_ + ": " + byte_at(offset) + ": a record cut short" + (in_chunk ? " in a chunk" : ""));
    }
    const uint8_t op = static_cast<uint8_t>(records[at]);
    uint64_t length = 0;
    std::memcpy(&length, records.data() + at + 1, 8);
    if (length > records.size() - at - 9) {
      throw InputError(source_ + ": " + byte_at(offset) + ": a record longer than " +
                       (in_chunk ? "its chunk" : "the file"));
    }
    if (!each(op, records.substr(at + 9, length), offset)) return;
    at += 9 + length;
  }
}

std::string_view Reader::data_section() const {
  // After the leading magic, up to the footer; its DataEnd record ends the data proper.
  return bytes_.substr(kMagic.size(), bytes_.size() - 2 * kMagic.size() - kFooterRecord);
}

std::string_view Reader::record_at(uint64_t offset, uint8_t op, const char* what) const {
  if (offset >= bytes_.size() || bytes_.size() - offset < 9 || static_cast<uint8_t>(bytes_[offset]) != op) {
    throw InputError(source_ + ": " + byte_at(offset) + ": the index points at no " + what);
  }
  uint64_t length = 0;
  std::memcpy(&length, bytes_.data() + offset + 1, 8);
  if (length > bytes_.size() - offset - 9) {
    throw InputError(source_ + ": " + byte_at(offset) + ": a " + what + " longer than the file");
  }
  return bytes_.substr(offset + 9, length);
}

const std::string& Reader::decompressed_chunk(std::string_view body, uint64_t offset) const {
  decompress_chunk(body, offset, chunk_buffer_);
  return chunk_buffer_;
}

void Reader::decompress_chunk(std::string_view body, uint64_t offset, std::string& out) const {
  Fields f(body, source_, offset, "chunk");
  f.number<uint64_t>();  // message start time
  f.number<uint64_t>();  // message end time
  const uint64_t size = f.number<uint64_t>();
  const uint32_t crc = f.number<uint32_t>();
  const std::string compression = f.text();
  const std::string_view data = f.bytes(f.number<uint64_t>());
  const std::string where = source_ + ": " + byte_at(offset) + ": ";
  if (compression.empty()) {
    if (data.size() != size)
      throw InputError(where + "an uncompressed chunk whose size is not its records' (a damaged file)");
    out.assign(data);
  } else if (compression == "zstd" || compression == "lz4") {
    decompress_into(out, compression, data, size, where);
  } else {
    throw InputError(where + "a chunk compressed as '" + compression + "': MCAP's are none, zstd and lz4");
  }
  if (crc != 0 && crc32(out) != crc) throw InputError(where + "a chunk whose CRC does not match (a damaged file)");
}

void Reader::read_summary(uint64_t summary_start) {
  const std::string_view summary = bytes_.substr(summary_start, bytes_.size() - kMagic.size() - summary_start);
  bool have_stats = false;
  walk_records(summary, summary_start, false, [&](uint8_t op, std::string_view body, uint64_t offset) {
    if (op == kSchema) {
      Schema s = schema_of(Fields(body, source_, offset, "schema"));
      schemas_[s.id] = std::move(s);
    } else if (op == kChannel) {
      Channel c = channel_of(Fields(body, source_, offset, "channel"));
      channels_[c.id] = std::move(c);
    } else if (op == kChunkIndex) {
      Fields f(body, source_, offset, "chunk index");
      f.number<uint64_t>();
      f.number<uint64_t>();
      ChunkRef c;
      c.offset = f.number<uint64_t>();
      const uint64_t length = f.number<uint64_t>();
      c.channels = f.id_map();
      c.region_end = c.offset + length + f.number<uint64_t>();  // the message indexes after it
      c.uncompressed = f.text().empty();
      if (c.offset >= summary_start || length > summary_start - c.offset) {
        throw InputError(source_ + ": " + byte_at(offset) + ": a chunk index that points outside the data section");
      }
      chunks_.push_back(std::move(c));
    } else if (op == kStatistics) {
      Fields f(body, source_, offset, "statistics");
      f.number<uint64_t>();  // messages
      f.number<uint16_t>();  // schemas
      f.number<uint32_t>();  // channels
      f.number<uint32_t>();  // attachments
      f.number<uint32_t>();  // metadata
      f.number<uint32_t>();  // chunks
      f.number<uint64_t>();  // first
      f.number<uint64_t>();  // last
      for (const auto& [id, n] : f.id_map()) counted_[id].messages = n;
      have_stats = true;
    }
    return true;
  });
  // Indexed: every chunk is listed, so the data section need not be scanned. A file that
  // keeps messages outside chunks has no chunk indexes and is scanned.
  indexed_ = !chunks_.empty() && !channels_.empty() && have_stats;
}

void Reader::scan_data_section() {
  // Every record up to DataEnd (what follows it, the summary, is not data), a chunk's inside.
  const auto on_record = [&](uint8_t op, std::string_view body, uint64_t offset, const auto& self) -> bool {
    if (op == kSchema) {
      Schema s = schema_of(Fields(body, source_, offset, "schema"));
      if (s.id != 0) schemas_[s.id] = std::move(s);
    } else if (op == kChannel) {
      Channel c = channel_of(Fields(body, source_, offset, "channel"));
      channels_[c.id] = std::move(c);
    } else if (op == kMessage) {
      Fields f(body, source_, offset, "message");
      const uint16_t channel = f.number<uint16_t>();
      f.number<uint32_t>();
      ChannelSpan& span = counted_[channel];
      span.include(f.number<uint64_t>());
      ++span.messages;
    } else if (op == kChunk) {
      const std::string& records = decompressed_chunk(body, offset);
      walk_records(records, offset, true, [&](uint8_t o, std::string_view b, uint64_t) {
        // A chunk holds schemas, channels and messages only (and its records live in the
        // one chunk buffer, which a chunk inside would overwrite).
        if (o == kChunk)
          throw InputError(source_ + ": " + byte_at(offset) + ": a chunk inside a chunk (a damaged file)");
        return self(o, b, offset, self);
      });
    } else if (op == kDataEnd) {
      Fields f(body, source_, offset, "data end");
      const uint32_t crc = f.number<uint32_t>();
      if (crc != 0 && crc32(bytes_.substr(0, offset)) != crc) {
        throw InputError(source_ + ": the data section's CRC does not match (a damaged file)");
      }
      return false;
    }
    return true;
  };
  walk_records(data_section(), kMagic.size(), false, [&](uint8_t op, std::string_view body, uint64_t offset) {
    return on_record(op, body, offset, on_record);
  });
}

std::map<uint16_t, ChannelSpan> Reader::channel_spans() const {
  std::map<uint16_t, ChannelSpan> out = counted_;
  if (!indexed_) return out;
  // The statistics count; the spans are the message indexes' times (no chunk decompressed).
  for (const ChunkRef& c : chunks_) {
    for (const auto& [id, at] : c.channels) {
      ChannelSpan& span = out[id];
      for_each_index_entry(at, [&](uint64_t log_time_ns, uint64_t) { span.include(log_time_ns); });
    }
    release_region(c);
  }
  return out;
}

void Reader::for_each_index_entry(uint64_t at, const std::function<void(uint64_t, uint64_t)>& each) const {
  Fields f(record_at(at, kMessageIndex, "message index"), source_, at, "message index");
  f.number<uint16_t>();  // its channel
  Fields entries(f.bytes(f.number<uint32_t>()), source_, at, "message index");
  while (!entries.done()) {
    const uint64_t log_time_ns = entries.number<uint64_t>();
    each(log_time_ns, entries.number<uint64_t>());
  }
}

void Reader::release_region(const ChunkRef& c) const {
  if (release_ && c.region_end > c.offset && c.region_end <= bytes_.size())
    release_(bytes_.substr(c.offset, c.region_end - c.offset));
}

void Reader::for_each_indexed_message(const ChunkRef& c, uint16_t channel,
                                      const std::function<void(std::string_view body)>& each) const {
  Fields chunk(record_at(c.offset, kChunk, "chunk"), source_, c.offset, "chunk");
  chunk.number<uint64_t>();  // message start time
  chunk.number<uint64_t>();  // message end time
  chunk.number<uint64_t>();  // the records' size
  chunk.number<uint32_t>();  // their CRC
  chunk.text();              // no compression
  const std::string_view records = chunk.bytes(chunk.number<uint64_t>());
  const uint64_t at_index = c.channels.at(channel);
  std::vector<uint64_t> offsets;
  for_each_index_entry(at_index, [&](uint64_t, uint64_t offset) { offsets.push_back(offset); });
  std::sort(offsets.begin(), offsets.end());  // file order, as a scan hands them out
  const auto no_message = [&] {
    return InputError(source_ + ": " + byte_at(at_index) + ": a message index that points at no message in its chunk");
  };
  for (const uint64_t at : offsets) {
    if (at > records.size() || records.size() - at < 9 || static_cast<uint8_t>(records[at]) != kMessage)
      throw no_message();
    uint64_t length = 0;
    std::memcpy(&length, records.data() + at + 1, 8);
    if (length > records.size() - at - 9) throw no_message();
    each(records.substr(at + 9, length));
  }
}

void Reader::for_each_message(uint16_t channel, const std::function<void(uint64_t, std::span<const uint8_t>)>& each,
                              Parallelism parallelism) const {
  const auto on_message = [&](std::string_view body, uint64_t offset) {
    Fields f(body, source_, offset, "message");
    if (f.number<uint16_t>() != channel) return;
    f.number<uint32_t>();
    const uint64_t log_time = f.number<uint64_t>();
    f.number<uint64_t>();
    const std::string_view data = f.rest();
    each(log_time, {reinterpret_cast<const uint8_t*>(data.data()), data.size()});
  };
  const auto in_chunk = [&](std::string_view body, uint64_t offset) {
    const std::string& records = decompressed_chunk(body, offset);
    walk_records(records, offset, true, [&](uint8_t op, std::string_view b, uint64_t) {
      if (op == kMessage) on_message(b, offset);
      return true;
    });
  };
  if (indexed_) {
    std::vector<const ChunkRef*> wanted;
    for (const ChunkRef& c : chunks_) {
      if (c.channels.contains(channel)) wanted.push_back(&c);  // a chunk of other topics: not decompressed
    }
    // An uncompressed chunk that holds other channels too is read in place through its
    // message index: its other messages (a camera's frames, say) are never touched, so
    // neither is its CRC, which runs over them. Any other chunk is read whole, its CRC checked.
    const auto in_place = [&](const ChunkRef& c) { return c.uncompressed && c.channels.size() > 1; };
    // Two buffers by turns: chunk k + 1 decompressed (beside, where allowed) while chunk k's
    // messages are handed out. The future joins in its destructor, also if `each` throws.
    std::string buffers[2];
    const auto prepare = [&](std::size_t k) {
      if (in_place(*wanted[k])) return;
      decompress_chunk(record_at(wanted[k]->offset, kChunk, "chunk"), wanted[k]->offset, buffers[k % 2]);
    };
    std::future<void> next;
    if (!wanted.empty()) prepare(0);
    for (std::size_t k = 0; k < wanted.size(); ++k) {
      if (next.valid()) next.get();
      if (k + 1 < wanted.size()) next = start_beside(parallelism, [&, k] { prepare(k + 1); });
      const ChunkRef& c = *wanted[k];
      if (in_place(c)) {
        for_each_indexed_message(c, channel, [&](std::string_view b) { on_message(b, c.offset); });
      } else {
        walk_records(buffers[k % 2], c.offset, true, [&](uint8_t op, std::string_view b, uint64_t) {
          if (op == kMessage) on_message(b, c.offset);
          return true;
        });
      }
      release_region(c);
    }
    return;
  }
  walk_records(data_section(), kMagic.size(), false, [&](uint8_t op, std::string_view body, uint64_t offset) {
    if (op == kMessage) on_message(body, offset);
    if (op == kChunk) in_chunk(body, offset);
    return op != kDataEnd;
  });
}

}  // namespace magnav::mcap
