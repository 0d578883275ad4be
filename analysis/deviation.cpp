#include "analysis/deviation.hpp"

#include <cmath>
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

// The CSV in pieces: `flush(piece)` hears each ~1 MB piece and the last, in order.
template <class Flush>
void deviation_rows(const AlignedRun& run, const Track& track, std::string& out, Flush flush) {
  constexpr std::size_t kPiece = std::size_t{1} << 20;
  out += "t_s,lap,s_mm,e_mm,heading_err_rad,region\n";
  const double L = track.length_mm;
  std::string regions;
  for (std::size_t i = 0; i < run.t_s.size(); ++i) {
    if (run.place[i] != Placement::on_track || !std::isfinite(run.e_mm[i])) continue;
    const double s_lap = track.closed ? run.s_mm[i] - run.lap[i] * L : run.s_mm[i];
    regions.clear();
    for (const TrackRegion& r : track.regions) {
      if (!region_holds(r, s_lap, L)) continue;
      if (!regions.empty()) regions += "; ";
      regions += r.name;
    }
    append_csv_number(out, run.t_s[i]);
    out += ',';
    append_csv_number(out, static_cast<double>(run.lap[i]));
    out += ',';
    append_csv_number(out, s_lap);
    out += ',';
    append_csv_number(out, run.e_mm[i]);
    out += ',';
    if (!run.heading_err_rad.empty() && std::isfinite(run.heading_err_rad[i])) append_csv_number(out, run.heading_err_rad[i]);
    out += ',';
    append_quoted(out, regions);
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
