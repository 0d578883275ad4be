#include "reporting/run_notes.hpp"

#include "core/format.hpp"
#include "core/track_crossings.hpp"

namespace magnav {

std::vector<std::string> track_notes(const std::string& source, const Track& track) {
  std::vector<std::string> lines;
  for (const std::string& note : track.load_notes) lines.push_back("warning: " + note);
  for (const TrackCrossing& c : find_track_crossings(track)) {
    lines.push_back(source + format(": note: the line crosses itself at (%.0f, %.0f) mm, s = %.0f and %.0f mm: "
                                    "samples there are placed by the robot's progress along the line",
                                    c.at.x_mm, c.at.y_mm, c.s_first_mm, c.s_second_mm));
  }
  return lines;
}

std::vector<std::string> aligned_notes(const std::string& log, const AlignedRun& a) {
  std::vector<std::string> lines;
  const OutsideCounts& o = a.outside;
  std::string left_out;
  const auto note = [&](std::size_t n, const char* what) {
    if (n > 0) left_out += (left_out.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  note(o.before_start, "behind the start");
  note(o.after_end, "past the end");
  note(o.off_line, "off the line");
  note(o.against_heading, "against the line's heading");
  note(o.no_position, "without a position");
  note(o.too_fast, "farther along the line than `max_speed_mm_s` allows");
  if (!left_out.empty()) lines.push_back(log + ": samples not on the track, left out: " + left_out);
  if (a.weighting == Weighting::distance) lines.push_back(log + ": no clock (t_s): weighted by the distance travelled");
  if (a.projection.off_perpendicular > 0) {
    lines.push_back(log + ": warning: " + std::to_string(a.projection.off_perpendicular) +
                    " samples' offsets are not square to the line (a projection fault: please report it with the log)");
  }
  return lines;
}

}  // namespace magnav
