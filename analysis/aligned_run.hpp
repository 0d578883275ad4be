// One aligned run, what the alignment gives the metrics and the figures: each sample's
// place on the track (or why it is left out), its arc length and lateral error on the
// chosen channel, the heading error and pitch, and the counts of the samples left out; the
// options the alignment takes. Plain data: analysis/align.hpp aligns a log into one.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>

#include "analysis/channel.hpp"
#include "core/concurrency.hpp"
#include "core/geometry.hpp"
#include "core/huge_pages.hpp"

namespace magnav {

// Which channel a run is scored on: automatic takes the true one where the log has it.
enum class ErrorChannel { automatic, truth, estimated };

inline constexpr double kDistanceGateMm = 200.0;

struct AlignOptions {
  ErrorChannel channel = ErrorChannel::automatic;  // automatic: true where present
  double gate_distance_mm = 0.0;    // farther from the line than this: off it (0: kDistanceGateMm, or the line's width)
  double gate_heading_deg = 100.0;  // heading off the tangent by more: against the line
  // Each sample is searched for within this far along the line either way of the last one
  // on it, plus as far as the clock allows (max_speed * dt; without a clock, as far as the
  // pose itself moved); the window is doubled until the closest point lies inside it
  // (project_following), so the window sizes the first try only, never the answer. With a
  // clock, a closest point farther along than margin + max_speed * dt is too_fast.
  double window_margin_mm = 50.0;
  double max_speed_mm_s = 2000.0;
  // How far the line sensor leads the axle, mm: added to s_odom_mm for a log without a
  // pose; for a log of the axle's pose alone (x_mm, y_mm), the sensor placed this far ahead
  // of it along heading_rad and scored there; for the sensor's pose alone, the axle placed
  // this far behind it for the heading error. A log of both points ignores it.
  double sensor_lead_mm = 0.0;
  double start_distance_mm = 100.0;  // open track: the log's first pose at most this far from its start
  double t_start_s = -std::numeric_limits<double>::infinity();  // samples outside [t_start, t_end] are left out
  double t_end_s = std::numeric_limits<double>::infinity();
  // A long pose log (200,000 samples or more) is aligned on two threads in chunks of about
  // this many samples, with the same result to the bit as one pass (align.cpp); 0: one
  // pass (the tests compare the two). Not a gate: not written into metrics.json.
  std::size_t chunk_samples = 65536;
  // The projected points (AlignedRun::pose_mm) are for the figures drawn from a run; an
  // analysis that draws none leaves them out (16 bytes a sample of fresh memory, not
  // needed). Not a gate: not written into metrics.json.
  bool keep_pose = true;
  // Whether a long log is aligned on a second core (analyze_run sets it from
  // AnalysisOptions::parallelism). Not a gate.
  Parallelism parallelism;
};

// Where a sample is, relative to the line.
// too_fast: its closest point lies farther along the line from the last sample on it than
// the robot can move in the time between (window_margin_mm + max_speed_mm_s * dt): a
// glitch in the pose, or a point cutting far across a corner. Logs without a clock have no
// such gate.
enum class Placement : unsigned char {
  on_track,
  before_start,
  after_end,
  off_line,
  against_heading,
  no_position,
  too_fast
};
const char* placement_name(Placement p);

struct OutsideCounts {
  std::size_t before_start = 0, after_end = 0, off_line = 0, against_heading = 0, no_position = 0, too_fast = 0;
};

// A sample is scored as lateral error only where the offset from its closest point on the
// line to the pose is square to the line's tangent there (to this tolerance), i.e. where
// the closest point is a true foot of the perpendicular, not a search window's edge.
// Vertices and piece ends, where the normal is a fan, are not checked.
inline constexpr double kPerpendicularToleranceMm = 1e-4;

// What the projection of each pose said of itself, over the samples on the track.
struct ProjectionCheck {
  std::size_t samples = 0;            // on the track, placed by a pose
  std::size_t off_perpendicular = 0;  // offset not square to the line: should be 0 (a projection bug)
  std::size_t widened = 0;            // found only once the search window was widened (fast or backward motion, a gap)
};

// Where the heading error is taken: against the line's tangent at the axle's closest
// point, or, for a log that places only its sensor (no axle pose, no sensor lead), at the
// sensor's.
enum class HeadingPoint { axle, sensor };
const char* heading_point_name(HeadingPoint p);

// What a run's statistics are weighted by: the time between samples (a log with a clock),
// or, for a log sampled by distance without one, the distance travelled along the line.
enum class Weighting { time, distance };
const char* weighting_name(Weighting w);

// One aligned run: arrays indexed by sample (the log's rows within [t_start, t_end]).
struct AlignedRun {
  Weighting weighting = Weighting::time;
  Column<double> t_s;        // NaN throughout without a clock
  Column<double> travel_mm;  // without a clock: the distance travelled along the line up to each sample
  Column<Placement> place;
  Column<double> s_mm;             // along the track (over laps on a closed track); off it: the last s on it
  Column<int> lap;                 // 0, 1, ...: laps counted at the start line (0 on an open track)
  Column<double> e_mm;             // the chosen channel; NaN where missing or off the track
  Column<double> e_other_mm;       // the other channel, when the log has both
  Column<double> heading_err_rad;  // heading - the line's tangent (at heading_at); empty without a heading
  HeadingPoint heading_at = HeadingPoint::axle;
  Column<double> pitch_deg;         // empty when the log has no pitch
  Column<Vec2> pose_mm;             // the point projected (sensor, else axle); empty without a pose
  Column<unsigned char> lost_flag;  // the robot's own line_lost flag, when logged
  std::size_t total_samples = 0;    // rows in the log
  std::size_t trimmed_samples = 0;  // rows outside [t_start, t_end]
  // Aligned in chunks: the samples redone from the window carried in from the chunk before,
  // until it met the chunk's own (align.cpp; a whole chunk where they never met).
  // Diagnostics, in no output.
  std::size_t redone_samples = 0;
  OutsideCounts outside;
  ProjectionCheck projection;
  bool closed = false;
  double lap_length_mm = 0.0;
  Channel channel = Channel::truth;
  std::optional<Channel> other_channel;  // none when only one channel exists
  std::string pitch_source;              // column used for pitch, "" when none
  std::string s_source;                  // "pose" | "s_odom_mm"
  AlignOptions options;                  // what it was aligned with

  // Sample i's arc length within its lap (s_mm itself on an open track).
  double s_in_lap_mm(std::size_t i) const { return closed ? s_mm[i] - lap[i] * lap_length_mm : s_mm[i]; }

  // What the statistics integrate over, sample by sample: t_s, or travel_mm without a clock.
  const Column<double>& weight_axis() const { return weighting == Weighting::time ? t_s : travel_mm; }

  // The ground truth's channel (e_mm or e_other_mm, for the loss rule), nullptr without one.
  const Column<double>* e_true() const {
    if (channel == Channel::truth) return &e_mm;
    return other_channel == Channel::truth ? &e_other_mm : nullptr;
  }
};

}  // namespace magnav
