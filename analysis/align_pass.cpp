#include "analysis/align_pass.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <future>
#include <limits>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/huge_pages.hpp"

namespace magnav::align_detail {

namespace {

// A log this long is aligned on two threads (below, a thread costs more than it saves).
constexpr std::size_t kParallelSamples = 200000;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

void count(OutsideCounts& o, Placement p) {
  switch (p) {
    case Placement::before_start:
      ++o.before_start;
      break;
    case Placement::after_end:
      ++o.after_end;
      break;
    case Placement::off_line:
      ++o.off_line;
      break;
    case Placement::against_heading:
      ++o.against_heading;
      break;
    case Placement::no_position:
      ++o.no_position;
      break;
    case Placement::too_fast:
      ++o.too_fast;
      break;
    case Placement::on_track:
      break;
  }
}

}  // namespace

AlignmentPass::AlignmentPass(const Columns& c, const Track& track, const AlignOptions& opt, const std::string& source,
                             RowSpan rows, const double* clock, bool took_t, bool took_pitch, AlignedRun& run)
    : c_(c),
      track_(track),
      opt_(opt),
      source_(source),
      rows_(rows),
      clock_(clock),
      took_t_(took_t),
      took_pitch_(took_pitch),
      timed_(c.t != nullptr),
      has_pose_(c.has_pose()),
      use_truth_(run.channel == Channel::truth),
      sensor_ahead_(c.pose_is_axle && opt.sensor_lead_mm > 0.0),
      axle_behind_(!c.pose_is_axle && !c.axle_x && c.heading && opt.sensor_lead_mm > 0.0),
      run_(run) {
  run.heading_at = c.pose_is_axle || c.axle_x || axle_behind_ ? HeadingPoint::axle : HeadingPoint::sensor;
}

void AlignmentPass::align_and_tally() {
  size_columns();
  if (chunked()) {
    align_in_chunks();
  } else {
    align_span(rows_.first, rows_.last, WindowState{false, 0.0, clock_[rows_.first], {}});
  }
  tally();
}

// The first pose: anywhere on a loop, or in a log trimmed to start later; on an open
// track, near its start.
TrackProjection AlignmentPass::project_first(Vec2 q) const {
  return !track_.closed && rows_.first == 0 ? project_following(track_, q, 0.0, 2.0 * opt_.start_distance_mm)
                                            : project_to_track(track_, q);
}

// Sample i's sensor and axle; false where the log does not place the sensor (an empty cell,
// or no heading to lead the axle's pose along).
bool AlignmentPass::points_of(std::size_t i, SamplePoints& p) const {
  const Vec2 q{c_.x[i], c_.y[i]};
  if (!std::isfinite(q.x_mm) || !std::isfinite(q.y_mm)) return false;
  const double lead = opt_.sensor_lead_mm;
  p.sensor = q;
  p.has_axle = c_.pose_is_axle;
  if (c_.pose_is_axle) p.axle = q;
  if (sensor_ahead_ || axle_behind_) {
    const double h = c_.heading[i];
    if (!std::isfinite(h)) return !sensor_ahead_;  // a sensor's own pose is placed without its axle
    const Vec2 ahead{lead * std::cos(h), lead * std::sin(h)};
    if (sensor_ahead_)
      p.sensor = q + ahead;
    else
      p.axle = q - ahead, p.has_axle = true;
  } else if (c_.axle_x) {
    p.axle = {c_.axle_x[i], c_.axle_y[i]};
    p.has_axle = std::isfinite(p.axle.x_mm) && std::isfinite(p.axle.y_mm);
  }
  return true;
}

// The heading against the line's tangent where the axle is (where the robot's heading is
// its motion's: a robot driving along a curve, whose sensor leads it onto the line, reads
// 0 there, not the tangent's turn between axle and sensor); at the sensor for a log that
// places no axle.
double AlignmentPass::heading_error_rad(std::size_t i, const SamplePoints& p, const TrackProjection& at_sensor) const {
  double tangent = at_sensor.heading_rad;
  if (p.has_axle && (!c_.pose_is_axle || sensor_ahead_)) {  // the point projected is not the axle
    const double lead = norm(p.sensor - p.axle);
    tangent = project_following(track_, p.axle, at_sensor.s_mm - lead, opt_.window_margin_mm + lead).heading_rad;
  }
  return wrap_angle_rad(c_.heading[i] - tangent);
}

// How far along the line either way a pose is looked for, after the last one's place: the
// margin, the pose's step (moved_mm), and twice the last pose's distance from the line. A
// pose offset e inside a bend of radius R has its closest point advance R / (R - e) times
// as fast as it moves, which is at most its step plus 2e wherever R >= e + step / 2; past
// a vertex turning up to 90 degrees the closest point jumps at most 2e tan(45°) = 2e. So a
// sparse log (5 m steps 3.3 m inside a chicane) is projected where its closest point is,
// not on the nearer foot the window held. (The window only sizes the first try: one that
// cuts the closest point is doubled, project_following.)
double AlignmentPass::window_for_step_mm(double moved_mm, double offset_prev_mm) const {
  return opt_.window_margin_mm + moved_mm + 2.0 * offset_prev_mm;
}

// One sample from the window the samples before it left (WindowState).
SampleAlignment AlignmentPass::align_one(std::size_t i, WindowState& w) const {
  const double L = track_.length_mm;
  SampleAlignment a{Placement::on_track, w.s_prev, kNan, kNan, 0, {kNan, kNan}};
  if (!has_pose_) {
    const double odom = c_.s_odom[i];
    if (!std::isfinite(odom)) {
      a.place = Placement::no_position;
    } else {
      a.s = odom + opt_.sensor_lead_mm;
      if (!track_.closed && a.s < 0.0) a.place = Placement::before_start;
      if (!track_.closed && a.s > L) a.place = Placement::after_end;
    }
    return a;
  }
  SamplePoints points;
  if (!points_of(i, points)) {
    a.place = Placement::no_position;
    return a;
  }
  const Vec2 q = points.sensor;
  a.sensor = q;
  TrackProjection pr;
  double reach_mm = std::numeric_limits<double>::infinity();  // how far along the line it may have moved
  if (!w.started) {
    if (!track_.closed && rows_.first == 0) {
      const double from_start = norm(q - track_.start.position);
      if (from_start > opt_.start_distance_mm) {
        throw InputError(source_ + ": " +
                         format("the log starts %.0f mm from the start of track '%s' (at most %.0f: "
                                "`start_distance_mm`): is this the right track, or its start?",
                                from_start, track_.name.c_str(), opt_.start_distance_mm));
      }
    }
    pr = project_first(q);
  } else {
    // Without a clock the pose's own step sizes the window, and no speed gates it (with
    // one, a pose that moved farther than the speed allows is found by the widening).
    const double moved_mm = timed_ ? opt_.max_speed_mm_s * std::max(0.0, clock_[i] - w.t_prev) : norm(q - w.q_prev);
    const double window_mm = window_for_step_mm(moved_mm, w.offset_prev_mm);
    pr = project_following(track_, q, w.s_prev, window_mm);
    if (timed_) reach_mm = window_mm;
  }
  if (pr.beyond_end_mm < 0.0) {
    a.place = Placement::before_start;
  } else if (pr.beyond_end_mm > 0.0) {
    a.place = Placement::after_end;
  } else if (pr.distance_mm > opt_.gate_distance_mm) {
    a.place = Placement::off_line;
  } else if (std::abs(pr.s_mm - w.s_prev) > reach_mm) {
    a.place = Placement::too_fast;
  } else if (c_.heading) {
    a.heading_err = heading_error_rad(i, points, pr);
    if (!std::isfinite(a.heading_err)) {
      a.heading_err = kNan;
    } else if (std::abs(a.heading_err) > deg_to_rad(opt_.gate_heading_deg)) {
      a.place = Placement::against_heading;
    }
  }
  if (a.place == Placement::on_track) {
    a.s = pr.s_mm;
    a.e_pose = pr.lateral_mm;
    // Scored as lateral error only because the offset is square to the line (kOffPerpendicular
    // counts the samples where it is not: none, unless the projection is wrong).
    if (std::abs(pr.along_mm) > kPerpendicularToleranceMm) a.check |= kOffPerpendicular;
    if (pr.widenings > 0) a.check |= kWidened;
    // The window follows the robot both ways: one that backs up is measured where it is.
    w = {true, a.s, clock_[i], q, std::abs(pr.distance_mm)};
  }
  return a;
}

bool AlignmentPass::chunked() const {
  const std::size_t n = rows_.size();
  return opt_.parallelism.parallel() && opt_.chunk_samples > 0 && has_pose_ && n >= kParallelSamples &&
         n >= 2 * opt_.chunk_samples;
}

// The run's columns, sized once and written by index (in chunks, by both cores: each
// populates the fresh pages of the half it will write).
void AlignmentPass::size_columns() {
  const std::size_t n = rows_.size();
  const std::size_t split = chunked() ? n / 2 : n;
  const auto sized = [&](auto& v, bool wanted) {
    if (!wanted) return;
    if (split == n)
      reserve_with_huge_pages(v, n);
    else
      v.reserve(n);  // populated below, a half on each core
  };
  AlignedRun& r = run_;
  sized(r.t_s, !took_t_);
  sized(r.place, true);
  sized(r.s_mm, true);
  sized(r.lap, true);
  sized(r.e_mm, true);
  sized(r.e_other_mm, r.other_channel.has_value());
  sized(r.heading_err_rad, c_.heading != nullptr);
  sized(r.pitch_deg, c_.pitch && !took_pitch_);
  sized(r.lost_flag, c_.lost != nullptr);
  sized(r.pose_mm, has_pose_ && opt_.keep_pose);
  const auto for_each_column = [&](auto&& f) {
    f(r.t_s), f(r.place), f(r.s_mm), f(r.lap), f(r.e_mm), f(r.e_other_mm), f(r.heading_err_rad), f(r.pitch_deg),
        f(r.lost_flag), f(r.pose_mm);
  };
  if (split < n) {
    const auto populate = [&](std::size_t from, std::size_t to) {
      for_each_column([&](auto& v) {
        if (v.capacity() >= n) advise_huge_pages(v.data() + from, (to - from) * sizeof(*v.data()));
      });
    };
    std::future<void> upper = start_beside(opt_.parallelism, [&] { populate(split, n); });
    populate(0, split);
    upper.get();
  }
  for_each_column([&](auto& v) {
    if (v.capacity() >= n) v.resize(n);
  });
  checks_.assign(has_pose_ ? n : 0, 0);
}

// Sample i's alignment into the run's columns (a chunk redone overwrites its guess's).
void AlignmentPass::write(std::size_t i, const SampleAlignment& a) {
  const double L = track_.length_mm;
  const std::size_t k = i - rows_.first;
  if (has_pose_) checks_[k] = a.check;
  const bool on = a.place == Placement::on_track;
  const double truth = has_pose_ ? a.e_pose : (c_.e_true ? c_.e_true[i] : kNan);
  const double est = c_.e_est ? c_.e_est[i] : kNan;
  AlignedRun& r = run_;
  if (!took_t_) r.t_s[k] = clock_[i];
  r.place[k] = a.place;
  r.s_mm[k] = a.s;
  r.lap[k] = track_.closed && L > 0.0 ? static_cast<int>(std::floor(a.s / L)) : 0;
  r.e_mm[k] = on ? (use_truth_ ? truth : est) : kNan;
  if (r.other_channel) r.e_other_mm[k] = on ? (use_truth_ ? est : truth) : kNan;
  if (c_.heading) r.heading_err_rad[k] = on ? a.heading_err : kNan;
  if (c_.pitch && !took_pitch_) r.pitch_deg[k] = c_.pitch[i];
  if (c_.lost) r.lost_flag[k] = c_.lost[i] != 0.0 && std::isfinite(c_.lost[i]);
  if (has_pose_ && opt_.keep_pose) r.pose_mm[k] = a.sensor;
}

WindowState AlignmentPass::align_span(std::size_t from, std::size_t to, WindowState w) {
  for (std::size_t i = from; i < to; ++i) write(i, align_one(i, w));
  return w;
}

// In chunks on both cores, each taking the next (neither waits long on the other). The
// first chunk starts from the log's start; every other from a guess (chunk_guesses), as if
// the robot had just been there. Then, chunk after chunk, the true window at a chunk's end
// is carried on into the next until both put a sample on the line at the very same s: from
// there on both see the same window, so the guess's samples after it, and the window it
// ends with, are exactly what one pass gives. (A guess that never meets, e.g. on the wrong
// leg at a crossing or a lap off, is redone to its end: no faster there.)
void AlignmentPass::align_in_chunks() {
  const std::size_t chunks = rows_.size() / opt_.chunk_samples;  // >= 2
  const std::vector<WindowState> guess = chunk_guesses(chunks);
  std::vector<WindowState> ended(chunks);  // each chunk's window at its end, from its start
  std::atomic<std::size_t> next{1};
  const auto take_chunks = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < chunks;)
      ended[k] = align_span(chunk_begin(k, chunks), chunk_begin(k + 1, chunks), guess[k]);
  };
  std::future<void> helper = start_beside(opt_.parallelism, take_chunks);
  ended[0] = align_span(rows_.first, chunk_begin(1, chunks), WindowState{false, 0.0, clock_[rows_.first], {}});
  take_chunks();
  helper.get();
  WindowState w = ended[0];
  for (std::size_t k = 1; k < chunks; ++k) {
    bool met = false;
    for (std::size_t i = chunk_begin(k, chunks); i < chunk_begin(k + 1, chunks) && !met; ++i) {
      const std::size_t at = i - rows_.first;
      const bool guessed_on = run_.place[at] == Placement::on_track;
      const double guessed_s = run_.s_mm[at];
      const SampleAlignment a = align_one(i, w);
      write(i, a);
      ++run_.redone_samples;
      met = guessed_on && a.place == Placement::on_track && a.s == guessed_s;
    }
    if (met) w = ended[k];  // else w is already the window at the chunk's end
  }
}

// Each chunk's guess from a coarse pass over every kStride-th pose, each projected within
// a window around the last one's place (as wide as the robot's top speed over the stride,
// both ways), started as the alignment itself starts: the guesses then lie along the
// track where the robot has got to, laps included, not wherever the nearest leg is (a
// track that comes back near its start). A guess is the chunk's first pose near enough
// the line; a chunk without one is left to the carried window.
std::vector<WindowState> AlignmentPass::chunk_guesses(std::size_t chunks) const {
  constexpr std::size_t kStride = 256;
  const double L = track_.length_mm;
  std::vector<WindowState> guess(chunks, WindowState{});
  bool tracking = false;
  double s_c = 0.0, t_c = 0.0, e_c = 0.0;
  Vec2 q_c;
  const auto follow = [&](std::size_t j) {
    SamplePoints points;
    if (!points_of(j, points)) return false;
    const Vec2 q = points.sensor;
    TrackProjection pr;
    if (tracking) {
      // (On a loop less than half a lap each way: the same point a lap on is no nearer.)
      double reach = window_for_step_mm(timed_ ? opt_.max_speed_mm_s * (clock_[j] - t_c) : norm(q - q_c), e_c);
      if (track_.closed) reach = std::min(reach, 0.45 * L);
      pr = project_to_track_near(track_, q, s_c - reach, s_c + reach);
    } else {
      pr = project_first(q);
    }
    if (pr.distance_mm > opt_.gate_distance_mm || pr.beyond_end_mm != 0.0) return false;
    tracking = true, s_c = pr.s_mm, t_c = clock_[j], q_c = q, e_c = std::abs(pr.distance_mm);
    return true;
  };
  std::size_t i = rows_.first;
  for (std::size_t k = 1; k < chunks; ++k) {
    const std::size_t begin = chunk_begin(k, chunks), end = chunk_begin(k + 1, chunks);
    for (; i < begin; i += kStride) follow(i);
    guess[k] = {true, 0.0, clock_[begin], {}};
    for (std::size_t g = begin; g < end; ++g) {
      if (follow(g)) {
        guess[k] = {true, s_c, t_c, q_c, e_c};
        i = g + kStride;  // on through the chunk from there
        break;
      }
    }
  }
  return guess;
}

// The run's counts once every sample is in: where the samples lay, the distance travelled
// along the line (a log without a clock is weighted by it), and the projection's checks.
void AlignmentPass::tally() {
  AlignedRun& r = run_;
  for (const Placement p : r.place) count(r.outside, p);
  if (!timed_) {
    // Sample by sample, held where it is off the line.
    const std::size_t n = rows_.size();
    r.travel_mm.resize(n);
    double travel = 0.0, s_last = kNan;
    for (std::size_t k = 0; k < n; ++k) {
      if (r.place[k] == Placement::on_track) {
        if (std::isfinite(s_last)) travel += std::abs(r.s_mm[k] - s_last);
        s_last = r.s_mm[k];
      }
      r.travel_mm[k] = travel;
    }
  }
  for (std::size_t k = 0; k < checks_.size(); ++k) {
    if (r.place[k] != Placement::on_track) continue;
    ++r.projection.samples;
    r.projection.off_perpendicular += (checks_[k] & kOffPerpendicular) != 0;
    r.projection.widened += (checks_[k] & kWidened) != 0;
  }
}

}  // namespace magnav::align_detail
