#include "analysis/plausibility.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/option_names.hpp"
#include "core/stats.hpp"

namespace magnav::align_detail {

namespace {

[[noreturn]] void refuse(const std::string& source, const std::string& why) { throw InputError(source + ": " + why); }

// How far the pose moves over the rows (for the metres check): the sum only grows, so it
// stops once it is long enough.
double pose_path_mm(const Columns& c, RowSpan rows, double enough_mm) {
  double path_mm = 0.0;
  bool have_last = false;
  Vec2 last_pose;
  for (std::size_t i = rows.first; i < rows.last; ++i) {
    const Vec2 q{c.x[i], c.y[i]};
    if (!std::isfinite(q.x_mm) || !std::isfinite(q.y_mm)) continue;
    if (have_last) path_mm += norm(q - last_pose);
    last_pose = q, have_last = true;
    if (path_mm >= enough_mm) break;
  }
  return path_mm;
}

// What the samples that are not on the line were, and the option that would take each:
// for a refusal to say what to change if the track is the right one.
std::string what_would_change(const AlignedRun& run, const OutsideCounts& out) {
  struct Cause {
    std::size_t count;
    const char* what;
    const char* option;
    double value;
  };
  const AlignOptions& o = run.options;
  const Cause causes[] = {
      {out.off_line, "lie farther from the line than", "distance_gate_mm", o.gate_distance_mm},
      {out.too_fast, "moved along it faster than", "max_speed_mm_s", o.max_speed_mm_s},
      {out.against_heading, "head against it by more than", "heading_gate_deg", o.gate_heading_deg},
  };
  std::string text;
  for (const Cause& c : causes) {
    if (c.count == 0) continue;
    text += (text.empty() ? "" : "; ") + std::to_string(c.count) + " " + c.what + " " + option_ref(c.option) +
            format(" (%g)", c.value);
  }
  return text.empty() ? text : "If it is: " + text;
}

}  // namespace

void refuse_implausible_run(const AlignedRun& run, const Columns& c, const Track& track, RowSpan rows,
                            const std::string& source) {
  const double L = track.length_mm;
  const std::size_t n = rows.size();
  const OutsideCounts& out = run.outside;
  const std::size_t on_line = n - out.off_line - out.against_heading - out.no_position - out.too_fast;
  if (on_line < 10 || on_line * 2 < n) {
    refuse(source, "only " + std::to_string(on_line) + " of " + std::to_string(n) + " samples lie on track '" +
                       track.name + "': is this the right track? " + what_would_change(run, out));
  }
  const std::size_t scored = on_line - out.before_start - out.after_end;
  if (scored == 0) refuse(source, "no sample lies beside the line of track '" + track.name + "'");
  const bool has_pose = c.has_pose(), use_truth = run.channel == Channel::truth;
  if (has_pose) {
    // A robot following the line stays within centimetres of it; a typical distance of
    // many line widths means the log was recorded on another track.
    // The median (the upper one) is over 4 widths exactly when at most half the distances
    // (n / 2, rounded down) are within: counted in one pass, the values gathered only to
    // report the median of a log that is refused.
    const Column<double>& e_pose = *run.e_true();
    const auto distance_on = [&](auto&& each) {
      for (std::size_t k = 0; k < n; ++k) {
        if (run.place[k] == Placement::on_track) each(std::abs(e_pose[k]));
      }
    };
    std::size_t within = 0, samples = 0;
    const double far_mm = 4.0 * track.line_width_mm;
    distance_on([&](double d) { within += d <= far_mm, ++samples; });
    if (within <= samples / 2) {
      std::vector<double> dist;
      distance_on([&](double d) { dist.push_back(d); });
      const double median = median_of(std::move(dist));
      refuse(source, "the pose lies a median " + std::to_string(static_cast<long>(median)) + " mm off track '" +
                         track.name + "', more than 4 line widths (" + format("%g", far_mm) +
                         " mm): is this the right track? If it is, give the line's width (`line_width_mm`, now " +
                         format("%g", track.line_width_mm) + ")");
    }
    // Metres written into x_mm: the path shrinks a thousandfold.
    const double path_mm = pose_path_mm(c, rows, 0.02 * L);
    if (path_mm < 0.02 * L) {
      refuse(source,
             format("the pose moves only %.1f mm on a %.0f mm track: is it in metres? name the columns x_m, y_m "
                    "(or `rename` x_m=...)",
                    path_mm, L));
    }
  } else if (!track.closed) {
    const double s_max = *std::max_element(run.s_mm.begin(), run.s_mm.end());
    if (s_max > 1.25 * L + 100.0) {
      refuse(source, "s_odom_mm reaches " + std::to_string(static_cast<long>(s_max)) + " mm on a " +
                         std::to_string(static_cast<long>(L)) + " mm track '" + track.name +
                         "': is this the right track?");
    }
  }
  // A logged error column that is exactly zero everywhere is a placeholder, not data.
  const bool logged_channel = !use_truth || !has_pose;
  if (logged_channel) {
    const bool all_zero =
        std::all_of(run.e_mm.begin(), run.e_mm.end(), [](double e) { return std::isnan(e) || e == 0.0; });
    if (all_zero) {
      refuse(source,
             std::string(use_truth ? "e_true_mm" : "e_est_mm") +
                 " is 0 in every sample on the track: a placeholder, not a measurement (a pose log needs no error "
                 "column: drop it)");
    }
  }
}

}  // namespace magnav::align_detail
