// The bag benchmark's files and in-process figures (scripts/bench.sh):
// `magnav_bench_bag --write LOG.csv BAG.mcap TWIN.csv` writes the log's poses (the sensor's,
// sx_mm/sy_mm, with its heading) as an MCAP of nav_msgs/msg/Odometry in zstd chunks of about
// 1 MB, with message and chunk indexes, statistics and a summary (CRCs computed), the way
// rosbag2's MCAP writer lays a bag out, and TWIN.csv the same poses as a CSV (t_s, x_mm,
// y_mm, heading_rad, every number exact), so the two are the same run. `--camera-mb MB`
// adds a camera (sensor_msgs/msg/CompressedImage at 30 Hz of the log's clock, MB MiB of
// frames in all) whose frames share the chunks with the poses, as a recorder interleaves
// topics; `--chunks none` leaves the chunks uncompressed (rosbag2's default).
// `--read-ms BAG.mcap` prints "READ_MS DECOMPRESS_MS": the median of 5 reads of the bag's
// poses (read_log, as analyze reads them) and of 5 zstd decompressions of its chunks alone,
// the floor under any reader of it.
// (The reader is held to files its reference writer made in tests/; this writer only makes
// a big file to time.)
#include <zstd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/file_bytes.hpp"
#include "core/log_read.hpp"
#include "core/mcap_read.hpp"

namespace {

// Little-endian fields of an MCAP record body, and the records themselves.
struct Bytes {
  std::string b;
  template <class T>
  void put(T v) {
    b.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void text(const std::string& s) {
    put<uint32_t>(static_cast<uint32_t>(s.size()));
    b += s;
  }
  void record(uint8_t op, const std::string& body) {
    put(op);
    put<uint64_t>(body.size());
    b += body;
  }
};

// An Odometry message's CDR (little-endian): each number aligned to its size from the
// payload's start, after the 4-byte encapsulation header.
std::string odometry_cdr(double t_s, double x_m, double y_m, double yaw) {
  Bytes m;
  m.b = std::string("\x00\x01\x00\x00", 4);
  const auto align = [&](std::size_t n) {
    while ((m.b.size() - 4) % n) m.b += '\0';
  };
  const double sec = std::floor(t_s);
  m.put<int32_t>(static_cast<int32_t>(sec));
  m.put<uint32_t>(static_cast<uint32_t>(std::llround((t_s - sec) * 1e9)));
  for (const char* s : {"odom", "base_link"}) {
    align(4);
    m.text(std::string(s) + '\0');
  }
  align(8);
  for (double v : {x_m, y_m, 0.0, 0.0, 0.0, std::sin(yaw / 2), std::cos(yaw / 2)}) m.put(v);
  for (int k = 0; k < 36 + 6 + 36; ++k) m.put(0.0);  // pose covariance, twist, its covariance
  return m.b;
}

constexpr const char* kOdometrySchema =
    "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
    "geometry_msgs/TwistWithCovariance twist\n"
    "================================================================================\n"
    "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
    "================================================================================\n"
    "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"
    "================================================================================\n"
    "MSG: geometry_msgs/PoseWithCovariance\nPose pose\nfloat64[36] covariance\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"
    "================================================================================\n"
    "MSG: geometry_msgs/TwistWithCovariance\nTwist twist\nfloat64[36] covariance\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Twist\nVector3 linear\nVector3 angular\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";

constexpr const char* kCompressedImageSchema =
    "std_msgs/Header header\nstring format\nuint8[] data\n"
    "================================================================================\n"
    "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
    "================================================================================\n"
    "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";

// A camera frame as a robot's driver records it (sensor_msgs/msg/CompressedImage): `bytes`
// of JPEG-like payload (pseudo-random, so that zstd finds as little to squeeze as in a JPEG).
std::string compressed_image_cdr(double t_s, std::size_t bytes, uint64_t& noise) {
  Bytes m;
  m.b = std::string("\x00\x01\x00\x00", 4);
  const double sec = std::floor(t_s);
  m.put<int32_t>(static_cast<int32_t>(sec));
  m.put<uint32_t>(static_cast<uint32_t>(std::llround((t_s - sec) * 1e9)));
  m.text(std::string("camera") + '\0');
  while ((m.b.size() - 4) % 4) m.b += '\0';
  m.text(std::string("jpeg") + '\0');
  while ((m.b.size() - 4) % 4) m.b += '\0';
  m.put<uint32_t>(static_cast<uint32_t>(bytes));
  const std::size_t at = m.b.size();
  m.b.resize(at + bytes);
  for (std::size_t k = 0; k + 8 <= bytes; k += 8) {
    noise ^= noise << 13, noise ^= noise >> 7, noise ^= noise << 17;
    std::memcpy(m.b.data() + at + k, &noise, 8);
  }
  return m.b;
}

// One message of the bag: its channel (1 /odom, 2 the camera), log time and CDR.
struct Message {
  uint16_t channel;
  uint64_t ns;
  std::string data;
};

// The MCAP of `messages` (in log-time order) in chunks of about 1 MB, compressed by
// `codec` ("zstd" or "" for none), each channel's messages indexed per chunk, with
// statistics and a summary, the way rosbag2's MCAP writer lays a bag out.
std::string mcap_of(const std::vector<std::pair<Bytes, Bytes>>& schema_channel, const std::vector<Message>& messages,
                    const std::string& codec) {
  Bytes file, chunk_indexes;
  file.b = std::string("\x89MCAP0\r\n", 8);
  Bytes header;
  header.text("ros2"), header.text("magnav_bench_bag");
  file.record(0x01, header.b);
  for (const auto& [schema, channel] : schema_channel) file.record(0x03, schema.b), file.record(0x04, channel.b);
  std::string records;
  std::vector<std::vector<std::pair<uint64_t, uint64_t>>> index(schema_channel.size() + 1);  // per channel
  std::vector<uint64_t> counts(schema_channel.size() + 1, 0);
  uint64_t chunk_first = 0, chunk_last = 0, chunks = 0;
  const auto flush = [&] {
    if (records.empty()) return;
    std::string packed = records;
    if (codec == "zstd") {
      packed.assign(ZSTD_compressBound(records.size()), '\0');
      packed.resize(ZSTD_compress(packed.data(), packed.size(), records.data(), records.size(), 3));
    }
    Bytes chunk;
    chunk.put(chunk_first), chunk.put(chunk_last), chunk.put<uint64_t>(records.size());
    chunk.put<uint32_t>(magnav::mcap::crc32(records)), chunk.text(codec);
    chunk.put<uint64_t>(packed.size());
    chunk.b += packed;
    const uint64_t chunk_at = file.b.size();
    file.record(0x06, chunk.b);
    const uint64_t chunk_length = file.b.size() - chunk_at, index_at = file.b.size();
    Bytes offsets;
    for (uint16_t c = 1; c < index.size(); ++c) {
      if (index[c].empty()) continue;
      offsets.put(c), offsets.put<uint64_t>(file.b.size());
      Bytes mi;
      mi.put<uint16_t>(c), mi.put<uint32_t>(static_cast<uint32_t>(index[c].size() * 16));
      for (const auto& [ns, off] : index[c]) mi.put(ns), mi.put(off);
      file.record(0x07, mi.b);
      index[c].clear();
    }
    Bytes ci;
    ci.put(chunk_first), ci.put(chunk_last), ci.put(chunk_at), ci.put(chunk_length);
    ci.put<uint32_t>(static_cast<uint32_t>(offsets.b.size())), ci.b += offsets.b;
    ci.put<uint64_t>(file.b.size() - index_at), ci.text(codec), ci.put<uint64_t>(packed.size());
    ci.put<uint64_t>(records.size());
    chunk_indexes.record(0x08, ci.b);
    records.clear(), ++chunks;
  };
  uint32_t sequence = 0;
  for (const Message& msg : messages) {
    if (records.empty()) chunk_first = msg.ns;
    chunk_last = msg.ns;
    index[msg.channel].emplace_back(msg.ns, records.size());
    ++counts[msg.channel];
    Bytes m;
    m.put<uint16_t>(msg.channel), m.put<uint32_t>(sequence++), m.put(msg.ns), m.put(msg.ns);
    m.b += msg.data;
    Bytes r;
    r.record(0x05, m.b);
    records += r.b;
    if (records.size() >= (1u << 20)) flush();
  }
  flush();
  Bytes data_end;
  data_end.put<uint32_t>(0);
  file.record(0x0F, data_end.b);
  const uint64_t summary_at = file.b.size();
  for (const auto& [schema, channel] : schema_channel) file.record(0x03, schema.b), file.record(0x04, channel.b);
  const uint16_t n_channels = static_cast<uint16_t>(schema_channel.size());
  Bytes stats;
  stats.put<uint64_t>(messages.size()), stats.put<uint16_t>(n_channels), stats.put<uint32_t>(n_channels);
  stats.put<uint32_t>(0), stats.put<uint32_t>(0), stats.put<uint32_t>(static_cast<uint32_t>(chunks));  // attachments
  stats.put(messages.front().ns), stats.put(messages.back().ns);
  stats.put<uint32_t>(10u * n_channels);
  for (uint16_t c = 1; c <= n_channels; ++c) stats.put(c), stats.put(counts[c]);
  file.record(0x0B, stats.b);
  file.b += chunk_indexes.b;
  Bytes footer;
  footer.put(summary_at), footer.put<uint64_t>(0);
  file.b.append(1, '\x02');
  file.put<uint64_t>(20);
  file.b += footer.b;
  file.put<uint32_t>(magnav::mcap::crc32(std::string_view(file.b).substr(summary_at)));
  file.b += std::string("\x89MCAP0\r\n", 8);
  return file.b;
}

std::pair<Bytes, Bytes> schema_and_channel(uint16_t id, const char* type, const char* text, const char* topic) {
  Bytes schema, channel;
  schema.put<uint16_t>(id), schema.text(type), schema.text("ros2msg"), schema.text(text);
  channel.put<uint16_t>(id), channel.put<uint16_t>(id), channel.text(topic), channel.text("cdr"),
      channel.put<uint32_t>(0);
  return {schema, channel};
}

// The log's poses as /odom; with camera_mb, a camera at 30 Hz of the log's clock beside
// them, its frames camera_mb MiB in all, in the same chunks (as a recorder interleaves
// topics); `codec` compresses the chunks.
int write_bag(const char* log_path, const char* bag_path, const char* twin_path, double camera_mb,
              const std::string& codec) {
  using magnav::TelemetryColumn;
  const magnav::TelemetryTable log = magnav::read_log(log_path);
  const auto& t = *log.column(TelemetryColumn::t_s);
  const auto& x = *log.column(TelemetryColumn::sx_mm);
  const auto& y = *log.column(TelemetryColumn::sy_mm);
  const std::size_t n = t.size();
  std::vector<std::pair<Bytes, Bytes>> channels = {
      schema_and_channel(1, "nav_msgs/msg/Odometry", kOdometrySchema, "/odom")};
  if (camera_mb > 0) {
    channels.push_back(
        schema_and_channel(2, "sensor_msgs/msg/CompressedImage", kCompressedImageSchema, "/camera/image/compressed"));
  }
  const double frames = std::floor((t[n - 1] - t[0]) * 30.0) + 1.0;
  const std::size_t frame_bytes = camera_mb > 0 ? static_cast<std::size_t>(camera_mb * 1048576.0 / frames) / 8 * 8 : 0;
  std::vector<Message> messages;
  std::string twin = "t_s,x_mm,y_mm,heading_rad\n";
  char line[128];
  uint64_t noise = 0x9E3779B97F4A7C15ull;
  double next_frame_s = t[0];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = i + 1 < n ? i + 1 : i, k = i > 0 ? i - 1 : i;
    const double yaw = std::atan2(y[j] - y[k], x[j] - x[k]);
    const double t_s = std::round(t[i] * 1e9) / 1e9;
    const uint64_t ns = static_cast<uint64_t>(std::llround(t_s * 1e9));
    for (; frame_bytes > 0 && next_frame_s <= t_s; next_frame_s += 1.0 / 30.0) {
      const double at_s = std::round(next_frame_s * 1e9) / 1e9;
      messages.push_back(
          {2, static_cast<uint64_t>(std::llround(at_s * 1e9)), compressed_image_cdr(at_s, frame_bytes, noise)});
    }
    messages.push_back({1, ns, odometry_cdr(t_s, x[i] / 1000.0, y[i] / 1000.0, yaw)});
    // The CSV holds what the message holds: metres back to millimetres, the yaw of the quaternion.
    const double qz = std::sin(yaw / 2), qw = std::cos(yaw / 2);
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g\n", t_s, x[i] / 1000.0 * 1000.0, y[i] / 1000.0 * 1000.0,
                  std::atan2(2.0 * qw * qz, qw * qw - qz * qz));
    twin += line;
  }
  magnav::write_file_atomically(bag_path, mcap_of(channels, messages, codec));
  magnav::write_file_atomically(twin_path, twin);
  return 0;
}

template <class F>
double median_ms(F&& f) {
  std::vector<double> ms;
  for (int k = 0; k < 5; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

int read_ms(const char* bag_path) {
  const double read = median_ms([&] { magnav::read_log(bag_path); });
  // The chunks' bytes, found by the same walk of records (op, length) from the magic on.
  const magnav::FileBytes bytes(bag_path);
  const std::string_view f = bytes.view();
  std::vector<std::pair<std::string_view, uint64_t>> chunks;  // (compressed records, their size)
  for (std::size_t at = 8; at + 9 <= f.size();) {
    const auto op = static_cast<uint8_t>(f[at]);
    uint64_t len;
    std::memcpy(&len, f.data() + at + 1, 8);
    if (op == 0x0F) break;  // the data section's end
    if (op == 0x06) {
      const std::string_view body = f.substr(at + 9, len);
      uint64_t size, packed;
      std::memcpy(&size, body.data() + 16, 8);
      uint32_t codec_len;
      std::memcpy(&codec_len, body.data() + 28, 4);
      std::memcpy(&packed, body.data() + 32 + codec_len, 8);
      chunks.emplace_back(body.substr(40 + codec_len, packed), size);
    }
    at += 9 + len;
  }
  std::string out;
  const double decompress = median_ms([&] {
    for (const auto& [packed, size] : chunks) {
      out.resize(size);
      ZSTD_decompress(out.data(), out.size(), packed.data(), packed.size());
    }
  });
  std::printf("%.3f %.3f\n", read, decompress);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc >= 5 && std::string(argv[1]) == "--write") {
      double camera_mb = 0;
      std::string codec = "zstd";
      for (int k = 5; k + 1 < argc; k += 2) {
        if (std::string(argv[k]) == "--camera-mb") camera_mb = std::stod(argv[k + 1]);
        if (std::string(argv[k]) == "--chunks") codec = std::string(argv[k + 1]) == "none" ? "" : argv[k + 1];
      }
      return write_bag(argv[2], argv[3], argv[4], camera_mb, codec);
    }
    if (argc == 3 && std::string(argv[1]) == "--read-ms") return read_ms(argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "magnav_bench_bag: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr,
               "usage: magnav_bench_bag --write LOG.csv BAG.mcap TWIN.csv [--camera-mb MB] [--chunks zstd|none]\n"
               "       magnav_bench_bag --read-ms BAG.mcap\n");
  return 2;
}
