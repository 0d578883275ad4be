// The replay on the host (the firmware as the simulator builds it), and the comparison
// with the target's log that scripts/target-check.sh runs:
//   magnav_firmware_replay SECONDS|--stream FILE                      the host's log on stdout
//   magnav_firmware_replay SECONDS|--stream FILE --compare LOG [--exact]
// SECONDS replays the synthetic stream (replay.hpp), --stream a recorded one
// (hal_stream.hpp: `magnav simulate --record-hal`); --compare goes tick by tick against the
// target's LOG (--exact: every line must be identical).
// The comparison prints one line per field with the largest difference, and last
//   target: N ticks compared, max |Δ| ...
// It exits 1 when a line differs in its time or drivers state, when the logs differ in
// length, or when a float differs by more than its tolerance (see kFields).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/target/hal_stream.hpp"
#include "firmware/target/replay.hpp"

namespace {

std::string g_log;
void append(const char* text) { g_log += text; }

float float_of_hex(const std::string& h) {
  const uint32_t u = static_cast<uint32_t>(std::stoul(h, nullptr, 16));
  float f = 0.0f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

// The fields of a line after the time, with the tolerance of each and why. The host and
// the target compute the same float operations except where the compilers differ: GCC
// for Arm fuses a*b+c into one rounding (vfma), x86-64 without FMA rounds twice, and the
// two libms' sinf/atan2f/sqrtf may differ by an ulp. Those differences feed back through
// the controllers' integrators, so the bound is relative to each quantity's scale.
struct Field {
  const char* name;
  double tolerance;
};
constexpr Field kFields[] = {
    {"rate_left_sps", 1.0}, {"rate_right_sps", 1.0}, {"steer_mm_s", 0.01}, {"pitch_deg", 1e-4}, {"e_est_mm", 1e-4}};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') out.push_back(line);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::fprintf(stderr, "usage: magnav_firmware_replay SECONDS|--stream FILE [--compare TARGET_LOG [--exact]]\n");
    return 2;
  }
  std::size_t next = 1;
  int ticks = 0;
  std::vector<uint32_t> words;
  if (args[0] == "--stream") {
    if (args.size() < 2) {
      std::fprintf(stderr, "magnav_firmware_replay: --stream needs a file\n");
      return 2;
    }
    std::ifstream f(args[1], std::ios::binary);
    if (!f) {
      std::fprintf(stderr, "magnav_firmware_replay: %s: cannot open\n", args[1].c_str());
      return 2;
    }
    const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    words.resize(bytes.size() / 4);
    std::memcpy(words.data(), bytes.data(), words.size() * 4);
    ticks = magnav::fw::target::run_stream_replay(words.data(), words.size(), append, nullptr);
    next = 2;
  } else {
    ticks = magnav::fw::target::run_replay(std::atof(args[0].c_str()), append, nullptr);
  }
  if (ticks < 0) {
    std::fprintf(stderr, "%s", g_log.c_str());
    return 1;
  }
  const bool exact = args.size() > next + 2 && args[next + 2] == "--exact";
  if (args.size() < next + 2 || args[next] != "--compare") {
    std::fputs(g_log.c_str(), stdout);
    return 0;
  }
  std::ifstream in(args[next + 1]);
  if (!in) {
    std::fprintf(stderr, "magnav_firmware_replay: %s: cannot open\n", args[next + 1].c_str());
    return 2;
  }
  std::stringstream target_text;
  target_text << in.rdbuf();
  const auto host = lines_of(g_log), target = lines_of(target_text.str());
  if (host.size() != target.size()) {
    std::printf("target: %zu ticks, host: %zu: the logs differ in length\n", target.size(), host.size());
    return 1;
  }
  constexpr std::size_t n = sizeof kFields / sizeof kFields[0];
  double worst[n] = {};
  std::size_t identical = 0, bad = 0, first_beyond = host.size();
  std::string first_beyond_time;
  for (std::size_t k = 0; k < host.size(); ++k) {
    std::istringstream h(host[k]), t(target[k]);
    std::string th, tt, eh, et;
    h >> th;
    t >> tt;
    bool same = host[k] == target[k];
    identical += same;
    if (th != tt) ++bad;
    for (std::size_t f = 0; f < n; ++f) {
      h >> eh;
      t >> et;
      const double d = std::fabs(static_cast<double>(float_of_hex(eh)) - static_cast<double>(float_of_hex(et)));
      worst[f] = std::fmax(worst[f], d);
      if (d > (exact ? 0.0 : kFields[f].tolerance) && first_beyond == host.size())
        first_beyond = k, first_beyond_time = th;
    }
    h >> eh;
    t >> et;
    if (eh != et) ++bad;  // the drivers' state must agree
  }
  bool within = bad == 0;
  std::string summary;
  for (std::size_t f = 0; f < n; ++f) {
    const double tolerance = exact ? 0.0 : kFields[f].tolerance;
    std::printf("  %-16s max |diff| %-12.6g tolerance %g\n", kFields[f].name, worst[f], tolerance);
    within = within && worst[f] <= tolerance;
    char part[96];
    std::snprintf(part, sizeof part, "%s%s %.3g", f ? ", " : "", kFields[f].name, worst[f]);
    summary += part;
  }
  within = within && (!exact || identical == host.size());
  if (first_beyond < host.size()) {
    std::printf("  first beyond tolerance: tick %zu (t = %s us)\n", first_beyond, first_beyond_time.c_str());
  }
  std::printf("target: %zu ticks compared (%zu identical, %zu with another time or drivers state), max |Δ| %s%s\n",
              host.size(), identical, bad, summary.c_str(), within ? "" : " — OUT OF TOLERANCE");
  return within ? 0 : 1;
}
