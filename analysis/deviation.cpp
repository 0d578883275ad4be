#include "analysis/deviation.hpp"

#include <cmath>
#include <cstdint>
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

// The CSV in pieces: `flush(piece)` hears each ~1 MB piece and the last, in order.
template <class Flush>
void deviation_rows(const AlignedRun& run, const Track& track, std::string& out, Flush flush) {
  constexpr std::size_t kPiece = std::size_t{1} << 20;
  out += "t_s,lap,s_mm,e_mm,heading_err_rad,region\n";
  const double L = track.length_mm;
  RegionCell region(track);
  const bool has_heading = !run.heading_err_rad.empty();
  for (std::size_t i = 0; i < run.t_s.size(); ++i) {
    if (run.place[i] != Placement::on_track || !std::isfinite(run.e_mm[i])) continue;
    const double s_lap = track.closed ? run.s_mm[i] - run.lap[i] * L : run.s_mm[i];
    // The numbers through a cursor into one buffer (five numbers of at most 32 bytes).
    char buf[5 * 33];
    char* p = write_csv_number(buf, run.t_s[i]);
    *p++ = ',';
    p = write_csv_number(p, static_cast<double>(run.lap[i]));
    *p++ = ',';
    p = write_csv_number(p, s_lap);
    *p++ = ',';
    p = write_csv_number(p, run.e_mm[i]);
    *p++ = ',';
    if (has_heading && std::isfinite(run.heading_err_rad[i])) p = write_csv_number(p, run.heading_err_rad[i]);
    *p++ = ',';
    out.append(buf, static_cast<std::size_t>(p - buf));
    out += region.at(s_lap);
    out += '\n';
    if (out.size() >= kPiece) flush(out);
  }
  flush(out);
}

}  // namespace

std::string deviation_csv(const AlignedRun& run, const Track& track) {
  std::string out;
  // About 70 bytes a row: sized once, not regrown.
  out.reserve(64 + run.t_s.size() * 72);
  deviation_rows(run, track, out, [](std::string&) {});
  return out;
}

void write_deviation_csv(const std::string& path, const AlignedRun& run, const Track& track) {
  AtomicFileWriter file(path);
  std::string piece;
  piece.reserve((std::size_t{1} << 20) + 4096);
  deviation_rows(run, track, piece, [&](std::string& p) {
    file.append(p);
    p.clear();
  });
  file.commit();
}

}  // namespace magnav
