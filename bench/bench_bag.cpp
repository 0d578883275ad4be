// The bag benchmark's files and in-process figures (scripts/bench.sh):
// `magnav_bench_bag --write LOG.csv BAG.mcap TWIN.csv` writes the log's poses (the sensor's,
// sx_mm/sy_mm, with its heading) as an MCAP of nav_msgs/msg/Odometry in zstd chunks of about
// 1 MB, with message and chunk indexes, statistics and a summary (CRCs computed), the way
// rosbag2's MCAP writer lays a bag out, and TWIN.csv the same poses as a CSV (t_s, x_mm,
// y_mm, heading_rad, every number exact), so the two are the same run.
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

int write_bag(const char* log_path, const char* bag_path, const char* twin_path) {
  using magnav::TelemetryColumn;
  const magnav::TelemetryTable log = magnav::read_log(log_path);
  const auto& t = *log.column(TelemetryColumn::t_s);
  const auto& x = *log.column(TelemetryColumn::sx_mm);
  const auto& y = *log.column(TelemetryColumn::sy_mm);
  const std::size_t n = t.size();
  Bytes schema, channel, file;
  schema.put<uint16_t>(1), schema.text("nav_msgs/msg/Odometry"), schema.text("ros2msg"), schema.text(kOdometrySchema);
  channel.put<uint16_t>(1), channel.put<uint16_t>(1), channel.text("/odom"), channel.text("cdr"),
      channel.put<uint32_t>(0);
  file.b = std::string("\x89MCAP0\r\n", 8);
  Bytes header;
  header.text("ros2"), header.text("magnav_bench_bag");
  file.record(0x01, header.b);
  file.record(0x03, schema.b);
  file.record(0x04, channel.b);
  std::string twin = "t_s,x_mm,y_mm,heading_rad\n";
  Bytes chunk_indexes;
  std::string records;
  std::vector<std::pair<uint64_t, uint64_t>> index;  // (log time, offset in the chunk)
  uint64_t first_ns = 0, last_ns = 0, chunk_first = 0, chunk_last = 0, chunks = 0;
  const auto flush = [&] {
    if (records.empty()) return;
    std::string packed(ZSTD_compressBound(records.size()), '\0');
    packed.resize(ZSTD_compress(packed.data(), packed.size(), records.data(), records.size(), 3));
    Bytes chunk;
    chunk.put(chunk_first), chunk.put(chunk_last), chunk.put<uint64_t>(records.size());
    chunk.put<uint32_t>(magnav::mcap::crc32(records)), chunk.text("zstd");
    chunk.put<uint64_t>(packed.size());
    chunk.b += packed;
    const uint64_t chunk_at = file.b.size();
    file.record(0x06, chunk.b);
    const uint64_t chunk_length = file.b.size() - chunk_at, index_at = file.b.size();
    Bytes mi;
    mi.put<uint16_t>(1), mi.put<uint32_t>(static_cast<uint32_t>(index.size() * 16));
    for (const auto& [ns, off] : index) mi.put(ns), mi.put(off);
    file.record(0x07, mi.b);
    Bytes ci;
    ci.put(chunk_first), ci.put(chunk_last), ci.put(chunk_at), ci.put(chunk_length);
    ci.put<uint32_t>(10), ci.put<uint16_t>(1), ci.put(index_at);
    ci.put<uint64_t>(file.b.size() - index_at), ci.text("zstd"), ci.put<uint64_t>(packed.size());
    ci.put<uint64_t>(records.size());
    chunk_indexes.record(0x08, ci.b);
    records.clear(), index.clear(), ++chunks;
  };
  char line[128];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = i + 1 < n ? i + 1 : i, k = i > 0 ? i - 1 : i;
    const double yaw = std::atan2(y[j] - y[k], x[j] - x[k]);
    const double t_s = std::round(t[i] * 1e9) / 1e9;
    const uint64_t ns = static_cast<uint64_t>(std::llround(t_s * 1e9));
    const std::string data = odometry_cdr(t_s, x[i] / 1000.0, y[i] / 1000.0, yaw);
    if (records.empty()) chunk_first = ns;
    chunk_last = ns;
    if (i == 0) first_ns = ns;
    last_ns = ns;
    index.emplace_back(ns, records.size());
    Bytes m;
    m.put<uint16_t>(1), m.put<uint32_t>(static_cast<uint32_t>(i)), m.put(ns), m.put(ns);
    m.b += data;
    Bytes r;
    r.record(0x05, m.b);
    records += r.b;
    // The CSV holds what the message holds: metres back to millimetres, the yaw of the quaternion.
    const double qz = std::sin(yaw / 2), qw = std::cos(yaw / 2);
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g\n", t_s, x[i] / 1000.0 * 1000.0, y[i] / 1000.0 * 1000.0,
                  std::atan2(2.0 * qw * qz, qw * qw - qz * qz));
    twin += line;
    if (records.size() >= (1u << 20)) flush();
  }
  flush();
  Bytes data_end;
  data_end.put<uint32_t>(0);
  file.record(0x0F, data_end.b);
  const uint64_t summary_at = file.b.size();
  file.record(0x03, schema.b);
  file.record(0x04, channel.b);
  Bytes stats;
  stats.put<uint64_t>(n), stats.put<uint16_t>(1), stats.put<uint32_t>(1), stats.put<uint32_t>(0);  // attachments
  stats.put<uint32_t>(0), stats.put<uint32_t>(static_cast<uint32_t>(chunks)), stats.put(first_ns), stats.put(last_ns);
  stats.put<uint32_t>(10), stats.put<uint16_t>(1), stats.put<uint64_t>(n);
  file.record(0x0B, stats.b);
  file.b += chunk_indexes.b;
  Bytes footer;
  footer.put(summary_at), footer.put<uint64_t>(0);
  file.b.append(1, '\x02');
  file.put<uint64_t>(20);
  file.b += footer.b;
  file.put<uint32_t>(magnav::mcap::crc32(std::string_view(file.b).substr(summary_at)));
  file.b += std::string("\x89MCAP0\r\n", 8);
  magnav::write_file_atomically(bag_path, file.b);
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
    if (argc == 5 && std::string(argv[1]) == "--write") return write_bag(argv[2], argv[3], argv[4]);
    if (argc == 3 && std::string(argv[1]) == "--read-ms") return read_ms(argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "magnav_bench_bag: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr, "usage: magnav_bench_bag --write LOG.csv BAG.mcap TWIN.csv | --read-ms BAG.mcap\n");
  return 2;
}
