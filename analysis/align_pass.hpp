// The alignment's pass over the samples (align.cpp's align_columns drives it): each pose
// projected onto the track within a window that follows the robot, each sample placed (on
// the track, off the line, before the start, ...), and the run's columns written by index.
// A long log is aligned in chunks on two cores, each chunk's window guessed and then
// reconciled with the one a single pass would have carried in, so the result is the
// single pass's to the bit. Internal to analysis/.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "analysis/aligned_run.hpp"
#include "core/track.hpp"

namespace magnav::align_detail {

// The columns the alignment reads, each a log's values (nullptr when it has none). x, y:
// the pose projected, the leading sensor's (sx_mm, sy_mm) where the log has it, else the
// axle's; axle_x, axle_y: the axle's beside a sensor's.
struct Columns {
  const double *t, *e_true, *e_est, *x, *y, *heading, *s_odom, *lost, *pitch;
  const double *axle_x = nullptr, *axle_y = nullptr;
  bool pose_is_axle = false;  // x, y are the axle's (the log has no sensor point)
  std::string pitch_source;
  bool has_pose() const { return x && y; }
};

// Where a sample's sensor (the point scored) and axle (the point whose heading is the
// robot's) are, from the log's pose and, where it lacks one of them, the sensor lead
// along the heading.
struct SamplePoints {
  Vec2 sensor, axle;
  bool has_axle = false;
};

// Where the projection window is: it follows the last sample on the line (s_prev, at
// t_prev) once there has been one.
struct WindowState {
  bool started = false;
  double s_prev = 0.0, t_prev = 0.0;
  Vec2 q_prev;
  double offset_prev_mm = 0.0;  // |the last pose's distance from the line|
};

// One sample's alignment (the run's columns hold what follows from it). `check`: what the
// projection of a pose on the track says of itself (kWidened, kOffPerpendicular).
struct SampleAlignment {
  Placement place;
  double s, e_pose, heading_err;
  unsigned char check = 0;
  Vec2 sensor;  // the point projected (NaN without one)
};
inline constexpr unsigned char kWidened = 1, kOffPerpendicular = 2;

// The rows aligned: [first, last) of the log's n_all.
struct RowSpan {
  std::size_t first = 0, last = 0, n_all = 0;
  std::size_t size() const { return last > first ? last - first : 0; }
};

class AlignmentPass {
 public:
  // `run` has its channel chosen; `clock` is the log's time over all its rows (NaN
  // throughout without a clock); took_t / took_pitch: the run already holds those columns.
  AlignmentPass(const Columns& c, const Track& track, const AlignOptions& opt, const std::string& source, RowSpan rows,
                const double* clock, bool took_t, bool took_pitch, AlignedRun& run);
  // Aligns every sample and writes the run's columns, then its counts (outside, travel,
  // the projection's self-checks).
  void align_and_tally();

 private:
  TrackProjection project_first(Vec2 q) const;
  double window_for_step_mm(double moved_mm, double offset_prev_mm) const;
  bool points_of(std::size_t i, SamplePoints& p) const;
  double heading_error_rad(std::size_t i, const SamplePoints& p, const TrackProjection& at_sensor) const;
  SampleAlignment align_one(std::size_t i, WindowState& w) const;
  void write(std::size_t i, const SampleAlignment& a);
  WindowState align_span(std::size_t from, std::size_t to, WindowState w);
  bool chunked() const;
  void size_columns();
  void align_in_chunks();
  std::vector<WindowState> chunk_guesses(std::size_t chunks) const;
  std::size_t chunk_begin(std::size_t k, std::size_t chunks) const { return rows_.first + k * rows_.size() / chunks; }
  void tally();

  const Columns& c_;
  const Track& track_;
  const AlignOptions& opt_;
  const std::string& source_;
  const RowSpan rows_;
  const double* clock_;
  const bool took_t_, took_pitch_, timed_, has_pose_, use_truth_;
  // The lead places the sensor ahead of an axle's pose (sensor_ahead_), or the axle behind
  // a sensor's (axle_behind_), along the heading.
  const bool sensor_ahead_, axle_behind_;
  AlignedRun& run_;
  std::vector<unsigned char> checks_;  // each pose's SampleAlignment::check, by index
};

}  // namespace magnav::align_detail
