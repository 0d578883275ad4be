#include "analysis/deviation.hpp"

#include <cmath>
#include <cstdint>
#include <future>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/telemetry.hpp"

namespace magnav {

namespace {

// RFC 4180: a cell with a comma, quote or newline is quoted, its quotes doubled.
void append_quoted(std::string& out, const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) {
    out += s;
    return;
  }
  out += '"';
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace

namespace {

// The region cell of a row: the names of the regions holding s_lap, "; "-separated, quoted
// as RFC 4180 asks. It changes only where s crosses a region's end, so the text is kept for
// the last set of regions (a bit mask while there are at most 64).
class RegionCell {
 public:
  explicit RegionCell(const Track& track) : track_(track), cacheable_(track.regions.size() <= 64) {}

  const std::string& at(double s_lap) {
    uint64_t mask = 0;
    if (cacheable_) {
      for (std::size_t k = 0; k < track_.regions.size(); ++k) {
        if (region_holds(track_.regions[k], s_lap, track_.length_mm)) mask |= uint64_t{1} << k;
      }
      if (valid_ && mask == mask_) return cell_;
    }
    std::string names;
    for (const TrackRegion& r : track_.regions) {
      if (!region_holds(r, s_lap, track_.length_mm)) continue;
      if (!names.empty()) names += "; ";
      names += r.name;
    }
    cell_.clear();
    append_quoted(cell_, names);
    mask_ = mask;
    valid_ = cacheable_;
    return cell_;
  }

 private:
  const Track& track_;
  bool cacheable_;
  bool valid_ = false;
  uint64_t mask_ = 0;
  std::string cell_;
};

constexpr const char* kHeader = "t_s,lap,s_mm,e_mm,heading_err_rad,region\n";

// Rows [begin, end) of the CSV (no header) in pieces: `flush(piece)` hears each ~1 MB piece
// and the last, in order. Times are the log's own, written so they read back exactly;
// s and e to 0.1 um and the heading error to 1 urad (deviation.hpp).
template <class Flush>
void deviation_rows(const AlignedRun& run, const Track& track, std::size_t begin, std::size_t end, std::string& out,
                    Flush flush) {
  constexpr std::size_t kPiece = std::size_t{1} << 20;
  const double L = track.length_mm;
  RegionCell region(track);
  const bool has_heading = !run.heading_err_rad.empty();
  for (std::size_t i = begin; i < end; ++i) {
    if (run.place[i] != Placement::on_track || !std::isfinite(run.e_mm[i])) continue;
    const double s_lap = track.closed ? run.s_mm[i] - run.lap[i] * L : run.s_mm[i];
    // The numbers through a cursor into one buffer (five numbers of at most 32 bytes).
    char buf[5 * 33];
    char* p = write_csv_number(buf, run.t_s[i]);
    *p++ = ',';
    p = write_csv_number(p, static_cast<double>(run.lap[i]));
    *p++ = ',';
    p = write_csv_number_rounded(p, s_lap, RoundedDecimals::four);
    *p++ = ',';
    p = write_csv_number_rounded(p, run.e_mm[i], RoundedDecimals::four);
    *p++ = ',';
    if (has_heading && std::isfinite(run.heading_err_rad[i])) {
      p = write_csv_number_rounded(p, run.heading_err_rad[i], RoundedDecimals::six);
    }
    *p++ = ',';
    out.append(buf, static_cast<std::size_t>(p - buf));
    out += region.at(s_lap);
    out += '\n';
    if (out.size() >= kPiece) flush(out);
  }
  flush(out);
}

// About 70 bytes a row.
constexpr std::size_t kRowBytes = 72;

}  // namespace

std::string deviation_csv(const AlignedRun& run, const Track& track) {
  std::string out = kHeader;
  out.reserve(64 + run.t_s.size() * kRowBytes);  // sized once, not regrown
  deviation_rows(run, track, 0, run.t_s.size(), out, [](std::string&) {});
  return out;
}

void write_deviation_csv(const std::string& path, const AlignedRun& run, const Track& track) {
  AtomicFileWriter file(path);
  file.append(kHeader);
  const std::size_t n = run.t_s.size();
  // A long log's second half is formatted on a thread of its own while the first is written
  // (rows are independent); a short one is done before a thread would start. The future
  // joins in its destructor, also if the first half throws.
  constexpr std::size_t kThreadRows = 100000;
  const std::size_t mid = n >= kThreadRows ? n / 2 : n;
  std::future<std::string> second;
  if (mid < n) {
    second = std::async(std::launch::async, [&] {
      std::string tail;
      tail.reserve((n - mid) * kRowBytes);
      deviation_rows(run, track, mid, n, tail, [](std::string&) {});
      return tail;
    });
  }
  std::string piece;
  piece.reserve((std::size_t{1} << 20) + 4096);
  deviation_rows(run, track, 0, mid, piece, [&](std::string& p) {
    file.append(p);
    p.clear();
  });
  if (second.valid()) file.append(second.get());
  file.commit();
}

}  // namespace magnav
