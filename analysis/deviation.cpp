#include "analysis/deviation.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "core/huge_pages.hpp"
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

std::string deviation_csv(const AlignedRun& run, const Track& track) {
  std::string out = "t_s,lap,s_mm,e_mm,heading_err_rad,region\n";
  // About 70 bytes a row: sized once, so a million-row log is not copied a dozen times.
  out.reserve(out.size() + run.t_s.size() * 72);
  advise_huge_pages(out.data(), out.capacity());
  const double L = track.length_mm;
  std::vector<std::string> names;
  for (const TrackRegion& r : track.regions) names.push_back(r.name);
  std::string regions;
  for (std::size_t i = 0; i < run.t_s.size(); ++i) {
    if (run.place[i] != Placement::on_track || !std::isfinite(run.e_mm[i])) continue;
    const double s_lap = track.closed ? run.s_mm[i] - run.lap[i] * L : run.s_mm[i];
    regions.clear();
    for (std::size_t k = 0; k < track.regions.size(); ++k) {
      if (!region_holds(track.regions[k], s_lap, L)) continue;
      if (!regions.empty()) regions += "; ";
      regions += names[k];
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
  }
  return out;
}

}  // namespace magnav
