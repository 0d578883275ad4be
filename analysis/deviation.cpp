#include "analysis/deviation.hpp"

#include <cmath>

#include "core/telemetry.hpp"

namespace magnav {

namespace {

std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::string deviation_csv(const AlignedRun& run, const Track& track) {
  std::string out = "t_s,lap,s_mm,e_mm,heading_err_rad,region\n";
  const double L = track.length_mm;
  for (std::size_t i = 0; i < run.t_s.size(); ++i) {
    if (run.place[i] != Placement::on_track || !std::isfinite(run.e_mm[i])) continue;
    const double s_lap = track.closed ? run.s_mm[i] - run.lap[i] * L : run.s_mm[i];
    std::string regions;
    for (const TrackRegion& r : track.regions) {
      if (region_holds(r, s_lap, L)) regions += (regions.empty() ? "" : "; ") + r.name;
    }
    append_csv_number(out, run.t_s[i]);
    out += "," + std::to_string(run.lap[i]) + ",";
    append_csv_number(out, s_lap);
    out += ",";
    append_csv_number(out, run.e_mm[i]);
    out += ",";
    if (!run.heading_err_rad.empty() && std::isfinite(run.heading_err_rad[i])) append_csv_number(out, run.heading_err_rad[i]);
    out += "," + quoted(regions) + "\n";
  }
  return out;
}

}  // namespace magnav
