#include "analysis/align.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <future>

#include "core/error.hpp"
#include "core/huge_pages.hpp"
#include "core/format.hpp"
#include "core/stats.hpp"

namespace magnav {

const char* placement_name(Placement p) {
  switch (p) {
    case Placement::on_track: return "on_track";
    case Placement::before_start: return "before_start";
    case Placement::after_end: return "after_end";
    case Placement::off_line: return "off_line";
    case Placement::against_heading: return "against_heading";
    case Placement::no_position: return "no_position";
    case Placement::too_fast: return "too_fast";
  }
  return "on_track";
}

const char* weighting_name(Weighting w) { return w == Weighting::time ? "time" : "distance"; }

namespace {

[[noreturn]] void refuse(const std::string& source, const std::string& why) { throw InputError(source + ": " + why); }

// A column, or nullptr when the log has none or only missing values in it.
const std::vector<double>* column_with_data(const TelemetryTable& t, TelemetryColumn c) {
  return column_has_values(t, c) ? t.column(c) : nullptr;
}

double median_step_s(const std::vector<double>& t, std::size_t first, std::size_t last) {
  if (last - first < 2) return 0.0;
  std::vector<double> d;
  reserve_with_huge_pages(d, last - first - 1);
  for (std::size_t i = first + 1; i < last; ++i) d.push_back(t[i] - t[i - 1]);
  return median_of(std::move(d));
}

// Whether the median (the upper one, median_in_place's) of the values reaches `at_least`,
// without a copy to select in: the sorted values' element k = n / 2 does exactly when at
// most k values lie below. A million-row log's check then costs one pass, not 8 MB.
template <class Value>
bool median_at_least(std::size_t n, double at_least, Value value) {
  std::size_t below = 0;
  for (std::size_t i = 0; i < n; ++i) below += value(i) < at_least;
  return below <= n / 2;
}

void count(OutsideCounts& o, Placement p) {
  switch (p) {
    case Placement::before_start: ++o.before_start; break;
    case Placement::after_end: ++o.after_end; break;
    case Placement::off_line: ++o.off_line; break;
    case Placement::against_heading: ++o.against_heading; break;
    case Placement::no_position: ++o.no_position; break;
    case Placement::too_fast: ++o.too_fast; break;
    case Placement::on_track: break;
  }
}

// Where the projection window is: it follows the last sample on the line (s_prev, at
// t_prev) once there has been one.
struct WindowState {
  bool started = false;
  double s_prev = 0.0, t_prev = 0.0;
  Vec2 q_prev;
};

// One sample's alignment (the run's columns hold what follows from it). `check`: what the
// projection of a pose on the track says of itself (kWidened, kOffPerpendicular).
struct SampleAlignment {
  Placement place;
  double s, e_pose, heading_err;
  unsigned char check = 0;
};
constexpr unsigned char kWidened = 1, kOffPerpendicular = 2;

// A log this long is aligned on two threads (below, a thread costs more than it saves).
constexpr std::size_t kParallelSamples = 200000;

constexpr TelemetryColumn kAlignedColumns[] = {
    TelemetryColumn::t_s,       TelemetryColumn::e_true_mm,   TelemetryColumn::e_est_mm,       TelemetryColumn::sx_mm,
    TelemetryColumn::sy_mm,     TelemetryColumn::x_mm,        TelemetryColumn::y_mm,           TelemetryColumn::heading_rad,
    TelemetryColumn::s_odom_mm, TelemetryColumn::line_lost,   TelemetryColumn::pitch_true_deg, TelemetryColumn::pitch_deg};

// The columns the alignment reads (kAlignedColumns), looked up once.
struct Columns {
  const std::vector<double> *t, *e_true, *e_est, *x, *y, *heading, *s_odom, *lost, *pitch;
  std::string pitch_source;
  bool has_pose() const { return x && y; }
};

Columns columns_of(const TelemetryTable& log) {
  // Each lookup below is of a column in kAlignedColumns (analyze parses no others).
  Columns c{};
  c.t = log.column(TelemetryColumn::t_s);
  c.e_true = column_with_data(log, TelemetryColumn::e_true_mm);
  c.e_est = column_with_data(log, TelemetryColumn::e_est_mm);
  c.x = column_with_data(log, TelemetryColumn::sx_mm);
  c.y = column_with_data(log, TelemetryColumn::sy_mm);
  if (!c.x || !c.y) {
    c.x = column_with_data(log, TelemetryColumn::x_mm);
    c.y = column_with_data(log, TelemetryColumn::y_mm);
  }
  if (!c.x || !c.y) c.x = c.y = nullptr;
  c.heading = column_with_data(log, TelemetryColumn::heading_rad);
  c.s_odom = column_with_data(log, TelemetryColumn::s_odom_mm);
  c.lost = log.column(TelemetryColumn::line_lost);
  c.pitch = column_with_data(log, TelemetryColumn::pitch_true_deg);
  c.pitch_source = c.pitch ? "pitch_true_deg" : "";
  if (!c.pitch) {
    c.pitch = column_with_data(log, TelemetryColumn::pitch_deg);
    c.pitch_source = c.pitch ? "pitch_deg" : "";
  }
  return c;
}

}  // namespace

std::span<const TelemetryColumn> aligned_telemetry_columns() { return kAlignedColumns; }

bool column_has_values(const TelemetryTable& log, TelemetryColumn c) {
  const std::vector<double>* v = log.column(c);
  return v && std::any_of(v->begin(), v->end(), [](double x) { return std::isfinite(x); });
}

namespace {

// `donor`: the same table as `log`, when the caller is done with it: its time and pitch
// columns are moved into the run instead of copied (when no rows are trimmed).
AlignedRun align_columns(const TelemetryTable& log, TelemetryTable* donor, const Track& track, const AlignOptions& opt,
                         const std::string& source) {
  const Columns c = columns_of(log);
  // A log without a clock (sampled by distance) is weighted by the distance travelled.
  const bool timed = c.t != nullptr;
  if (!timed && (std::isfinite(opt.t_start_s) || std::isfinite(opt.t_end_s))) {
    refuse(source, "--t-start/--t-end need a clock, and this log has none (no t_s or t_ms): leave them out");
  }
  AlignedRun run;
  run.weighting = timed ? Weighting::time : Weighting::distance;
  run.total_samples = log.rows();
  run.closed = track.closed;
  run.lap_length_mm = track.length_mm;
  run.options = opt;
  const bool has_pose = c.has_pose();
  const bool truth_available = has_pose || c.e_true;
  bool use_truth = false;
  switch (opt.channel) {
    case ErrorChannel::automatic: use_truth = truth_available; break;
    case ErrorChannel::truth:
      if (!truth_available) refuse(source, "no ground truth: the true channel needs a pose (x_mm, y_mm) or e_true_mm");
      use_truth = true;
      break;
    case ErrorChannel::estimated:
      if (!c.e_est) refuse(source, "no e_est_mm column: the estimated channel needs it");
      break;
  }
  if (!use_truth && !c.e_est) refuse(source, "no error channel: need a pose (x_mm, y_mm), e_true_mm or e_est_mm");
  run.channel = use_truth ? Channel::truth : Channel::estimated;
  if (use_truth && c.e_est) run.other_channel = Channel::estimated;
  if (!use_truth && truth_available) run.other_channel = Channel::truth;
  run.pitch_source = c.pitch_source;
  run.s_source = has_pose ? "pose" : "s_odom_mm";
  if (!has_pose && !c.s_odom) refuse(source, "no position: need x_mm/y_mm (or sx_mm/sy_mm) or s_odom_mm");

  // The rows within [t_start, t_end] (without a clock, all of them, at no time: NaN).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n_all = log.rows();
  std::vector<double> no_clock;
  if (!timed) no_clock.assign(n_all, nan);
  const std::vector<double>& t = timed ? *c.t : no_clock;
  const std::size_t first =
      timed ? static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), opt.t_start_s) - t.begin()) : 0;
  const std::size_t last = timed ? static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), opt.t_end_s) - t.begin()) : n_all;
  run.trimmed_samples = n_all - (last > first ? last - first : 0);
  const std::size_t n = last > first ? last - first : 0;
  if (n < 10) refuse(source, "too few samples (" + std::to_string(n) + "; need at least 10)");
  if (timed && !(t[last - 1] - t[first] > 0.0)) refuse(source, "t_s does not increase: the log spans no time");
  // A line follower's log steps a few to a hundred milliseconds; half a second or more is
  // a clock in another unit written into t_s.
  if (timed && median_at_least(last - first - 1, 0.5, [&](std::size_t k) { return t[first + k + 1] - t[first + k]; })) {
    refuse(source, format("t_s steps a median %g s: is the clock in milliseconds? name the column t_ms",
                          median_step_s(t, first, last)));
  }

  // A whole log given away: its time and pitch columns are the run's as they are.
  const auto take = [&](const std::vector<double>* column, std::vector<double>& into) {
    if (!donor || !column || n != n_all) return false;
    into = std::move(const_cast<std::vector<double>&>(*column));  // a column of *donor, which is log
    return true;
  };
  const bool took_t = take(c.t, run.t_s), took_pitch = take(c.pitch, run.pitch_deg);
  const std::vector<double>& t_in = took_t ? run.t_s : t;
  const double L = track.length_mm;

  // The first pose: anywhere on a loop, or in a log trimmed to start later; on an open
  // track, near its start.
  const auto project_first = [&](Vec2 q) {
    return !track.closed && first == 0 ? project_following(track, q, 0.0, 2.0 * opt.start_distance_mm)
                                       : project_to_track(track, q);
  };
  // One sample from the window the samples before it left (WindowState).
  const auto align_one = [&](std::size_t i, WindowState& w) {
    SampleAlignment a{Placement::on_track, w.s_prev, nan, nan};
    if (!has_pose) {
      const double odom = (*c.s_odom)[i];
      if (!std::isfinite(odom)) {
        a.place = Placement::no_position;
      } else {
        a.s = odom + opt.sensor_lead_mm;
        if (!track.closed && a.s < 0.0) a.place = Placement::before_start;
        if (!track.closed && a.s > L) a.place = Placement::after_end;
      }
      return a;
    }
    const Vec2 q{(*c.x)[i], (*c.y)[i]};
    if (!std::isfinite(q.x_mm) || !std::isfinite(q.y_mm)) {
      a.place = Placement::no_position;
      return a;
    }
    TrackProjection pr;
    double reach_mm = std::numeric_limits<double>::infinity();  // how far along the line it may have moved
    if (!w.started) {
      if (!track.closed && first == 0) {
        const double from_start = norm(q - track.start.position);
        if (from_start > opt.start_distance_mm) {
          refuse(source, format("the log starts %.0f mm from the start of track '%s' (at most %.0f: "
                                "--start-distance-mm): is this the right track, or its start?",
                                from_start, track.name.c_str(), opt.start_distance_mm));
        }
      }
      pr = project_first(q);
    } else {
      // Without a clock the pose's own step sizes the window, and no speed gates it (with
      // one, a pose that moved farther than the speed allows is found by the widening).
      const double moved_mm = timed ? opt.max_speed_mm_s * std::max(0.0, t_in[i] - w.t_prev) : norm(q - w.q_prev);
      const double window_mm = opt.window_margin_mm + moved_mm;
      pr = project_following(track, q, w.s_prev, window_mm);
      if (timed) reach_mm = window_mm;
    }
    if (pr.beyond_end_mm < 0.0) {
      a.place = Placement::before_start;
    } else if (pr.beyond_end_mm > 0.0) {
      a.place = Placement::after_end;
    } else if (pr.distance_mm > opt.gate_distance_mm) {
      a.place = Placement::off_line;
    } else if (std::abs(pr.s_mm - w.s_prev) > reach_mm) {
      a.place = Placement::too_fast;
    } else if (c.heading) {
      a.heading_err = wrap_angle_rad((*c.heading)[i] - pr.heading_rad);
      if (!std::isfinite(a.heading_err)) {
        a.heading_err = nan;
      } else if (std::abs(a.heading_err) > deg_to_rad(opt.gate_heading_deg)) {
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
      w = {true, a.s, t_in[i], q};
    }
    return a;
  };

  // The run's columns, sized once and written by index (two threads write halves of them).
  const bool chunked = opt.chunk_samples > 0 && has_pose && n >= kParallelSamples && n >= 2 * opt.chunk_samples;
  const std::size_t split = chunked ? n / 2 : n;  // where the two cores' halves of the sizing meet
  const auto sized = [&](auto& v, bool wanted) {
    if (!wanted) return;
    if (split == n) reserve_with_huge_pages(v, n);
    else v.reserve(n);  // populated below, a half on each core
  };
  sized(run.t_s, !took_t);
  sized(run.place, true);
  sized(run.s_mm, true);
  sized(run.lap, true);
  sized(run.e_mm, true);
  sized(run.e_other_mm, run.other_channel.has_value());
  sized(run.heading_err_rad, c.heading != nullptr);
  sized(run.pitch_deg, c.pitch && !took_pitch);
  sized(run.lost_flag, c.lost != nullptr);
  sized(run.pose_mm, has_pose && opt.keep_pose);
  const auto for_each_column = [&](auto&& f) {
    f(run.t_s), f(run.place), f(run.s_mm), f(run.lap), f(run.e_mm), f(run.e_other_mm), f(run.heading_err_rad),
        f(run.pitch_deg), f(run.lost_flag), f(run.pose_mm);
  };
  if (split < n) {
    // The fresh pages populated by both cores at once, each the half it will write.
    const auto populate = [&](std::size_t from, std::size_t to) {
      for_each_column([&](auto& v) {
        if (v.capacity() >= n) advise_huge_pages(v.data() + from, (to - from) * sizeof(*v.data()));
      });
    };
    std::future<void> upper = std::async(std::launch::async, populate, split, n);
    populate(0, split);
    upper.get();
  }
  for_each_column([&](auto& v) {
    if (v.capacity() >= n) v.resize(n);
  });
  // Each pose's SampleAlignment::check, written by index like the columns (a chunk redone
  // overwrites its guess's), counted once all are in.
  std::vector<unsigned char> checks(has_pose ? n : 0);
  const auto write = [&](std::size_t i, const SampleAlignment& a) {
    const std::size_t k = i - first;
    if (has_pose) checks[k] = a.check;
    const bool on = a.place == Placement::on_track;
    const double truth = has_pose ? a.e_pose : (c.e_true ? (*c.e_true)[i] : nan);
    const double est = c.e_est ? (*c.e_est)[i] : nan;
    if (!took_t) run.t_s[k] = t[i];
    run.place[k] = a.place;
    run.s_mm[k] = a.s;
    run.lap[k] = track.closed && L > 0.0 ? static_cast<int>(std::floor(a.s / L)) : 0;
    run.e_mm[k] = on ? (use_truth ? truth : est) : nan;
    if (run.other_channel) run.e_other_mm[k] = on ? (use_truth ? est : truth) : nan;
    if (c.heading) run.heading_err_rad[k] = on ? a.heading_err : nan;
    if (c.pitch && !took_pitch) run.pitch_deg[k] = (*c.pitch)[i];
    if (c.lost) run.lost_flag[k] = (*c.lost)[i] != 0.0 && std::isfinite((*c.lost)[i]);
    if (has_pose && opt.keep_pose) run.pose_mm[k] = {(*c.x)[i], (*c.y)[i]};
  };
  const auto align_span = [&](std::size_t from, std::size_t to, WindowState w) {
    for (std::size_t i = from; i < to; ++i) write(i, align_one(i, w));
    return w;
  };
  const WindowState at_start{false, 0.0, t_in[first], {}};
  if (split == n) {
    align_span(first, last, at_start);
  } else {
    // In chunks on both cores, each taking the next (neither waits long on the other).
    // The first chunk starts from the log's start; every other from a guess (below), as if
    // the robot had just been there. Then, chunk after chunk, the true window at a chunk's end is carried
    // on into the next until both put a sample on the line at the very same s: from there
    // on both see the same window, so the guess's samples after it, and the window it ends
    // with, are exactly what one pass gives. (A guess that never meets, e.g. on the wrong
    // leg at a crossing or a lap off, is redone to its end: no faster there.)
    const std::size_t chunks = n / opt.chunk_samples;  // >= 2
    const auto chunk_begin = [&](std::size_t k) { return first + k * n / chunks; };
    // Each chunk's guess from a coarse pass over every kStride-th pose, each projected
    // within a window around the last one's place (as wide as the robot's top speed over
    // the stride, both ways), started as the alignment itself starts: the guesses then lie
    // along the track where the robot has got to, laps included, not wherever the nearest
    // leg is (a track that comes back near its start). A guess is the chunk's first pose
    // near enough the line; a chunk without one is left to the carried window.
    std::vector<WindowState> guess(chunks, WindowState{});
    {
      constexpr std::size_t kStride = 256;
      bool tracking = false;
      double s_c = 0.0, t_c = 0.0;
      Vec2 q_c;
      const auto follow = [&](std::size_t j) {
        const Vec2 q{(*c.x)[j], (*c.y)[j]};
        if (!std::isfinite(q.x_mm) || !std::isfinite(q.y_mm)) return false;
        TrackProjection pr;
        if (tracking) {
          // (On a loop less than half a lap each way: the same point a lap on is no nearer.)
          double reach = opt.window_margin_mm + (timed ? opt.max_speed_mm_s * (t_in[j] - t_c) : norm(q - q_c));
          if (track.closed) reach = std::min(reach, 0.45 * L);
          pr = project_to_track_near(track, q, s_c - reach, s_c + reach);
        } else {
          pr = project_first(q);
        }
        if (pr.distance_mm > opt.gate_distance_mm || pr.beyond_end_mm != 0.0) return false;
        tracking = true, s_c = pr.s_mm, t_c = t_in[j], q_c = q;
        return true;
      };
      std::size_t i = first;
      for (std::size_t k = 1; k < chunks; ++k) {
        const std::size_t begin = chunk_begin(k), end = chunk_begin(k + 1);
        for (; i < begin; i += kStride) follow(i);
        guess[k] = {true, 0.0, t_in[begin], {}};
        for (std::size_t g = begin; g < end; ++g) {
          if (follow(g)) {
            guess[k] = {true, s_c, t_c, q_c};
            i = g + kStride;  // on through the chunk from there
            break;
          }
        }
      }
    }
    std::vector<WindowState> ended(chunks);  // each chunk's window at its end, from its start
    std::atomic<std::size_t> next{1};
    const auto take_chunks = [&] {
      for (std::size_t k; (k = next.fetch_add(1)) < chunks;) ended[k] = align_span(chunk_begin(k), chunk_begin(k + 1), guess[k]);
    };
    std::future<void> helper = std::async(std::launch::async, take_chunks);
    ended[0] = align_span(first, chunk_begin(1), at_start);
    take_chunks();
    helper.get();
    WindowState w = ended[0];
    for (std::size_t k = 1; k < chunks; ++k) {
      bool met = false;
      for (std::size_t i = chunk_begin(k); i < chunk_begin(k + 1) && !met; ++i) {
        const std::size_t at = i - first;
        const bool guessed_on = run.place[at] == Placement::on_track;
        const double guessed_s = run.s_mm[at];
        const SampleAlignment a = align_one(i, w);
        write(i, a);
        ++run.redone_samples;
        met = guessed_on && a.place == Placement::on_track && a.s == guessed_s;
      }
      if (met) w = ended[k];  // else w is already the window at the chunk's end
    }
  }
  for (const Placement p : run.place) count(run.outside, p);
  if (!timed) {
    // The distance travelled along the line, sample by sample (held where it is off it).
    run.travel_mm.resize(n);
    double travel = 0.0, s_last = nan;
    for (std::size_t k = 0; k < n; ++k) {
      if (run.place[k] == Placement::on_track) {
        if (std::isfinite(s_last)) travel += std::abs(run.s_mm[k] - s_last);
        s_last = run.s_mm[k];
      }
      run.travel_mm[k] = travel;
    }
  }
  for (std::size_t k = 0; k < checks.size(); ++k) {
    if (run.place[k] != Placement::on_track) continue;
    ++run.projection.samples;
    run.projection.off_perpendicular += (checks[k] & kOffPerpendicular) != 0;
    run.projection.widened += (checks[k] & kWidened) != 0;
  }
  // How far the pose moves (for the metres check below): the sum only grows, so it can
  // stop once it is long enough.
  double path_mm = 0.0;
  if (has_pose) {
    const double enough_mm = 0.02 * L;
    bool have_last = false;
    Vec2 last_pose;
    for (std::size_t i = first; i < last; ++i) {
      const Vec2 q{(*c.x)[i], (*c.y)[i]};
      if (!std::isfinite(q.x_mm) || !std::isfinite(q.y_mm)) continue;
      if (have_last) path_mm += norm(q - last_pose);
      last_pose = q, have_last = true;
      if (path_mm >= enough_mm) break;
    }
  }

  const OutsideCounts& out = run.outside;
  const std::size_t on_line = n - out.off_line - out.against_heading - out.no_position - out.too_fast;
  if (on_line < 10 || on_line * 2 < n) {
    refuse(source, "only " + std::to_string(on_line) + " of " + std::to_string(n) + " samples lie on track '" + track.name +
                       "': is this the right track?");
  }
  const std::size_t scored = on_line - out.before_start - out.after_end;
  if (scored == 0) refuse(source, "no sample lies beside the line of track '" + track.name + "'");
  if (has_pose) {
    // A robot following the line stays within centimetres of it; a typical distance of
    // many line widths means the log was recorded on another track.
    // The median (the upper one) is over 4 widths exactly when at most half the distances
    // (n / 2, rounded down) are within: counted in one pass, the values gathered only to
    // report the median of a log that is refused.
    const std::vector<double>& e_pose = *run.e_true();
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
      refuse(source, "the pose lies a median " + std::to_string(static_cast<long>(median)) + " mm off track '" + track.name +
                         "': is this the right track?");
    }
    // Metres written into x_mm: the path shrinks a thousandfold.
    if (path_mm < 0.02 * L) {
      refuse(source, format("the pose moves only %.1f mm on a %.0f mm track: is it in metres? name the columns x_m, y_m "
                            "(or --rename x_m=...)",
                            path_mm, L));
    }
  } else if (!track.closed) {
    const double s_max = *std::max_element(run.s_mm.begin(), run.s_mm.end());
    if (s_max > 1.25 * L + 100.0) {
      refuse(source, "s_odom_mm reaches " + std::to_string(static_cast<long>(s_max)) + " mm on a " +
                         std::to_string(static_cast<long>(L)) + " mm track '" + track.name + "': is this the right track?");
    }
  }
  // A logged error column that is exactly zero everywhere is a placeholder, not data.
  const bool logged_channel = !use_truth || !has_pose;
  if (logged_channel) {
    const bool all_zero = std::all_of(run.e_mm.begin(), run.e_mm.end(), [](double e) { return std::isnan(e) || e == 0.0; });
    if (all_zero) {
      refuse(source, std::string(use_truth ? "e_true_mm" : "e_est_mm") +
                         " is 0 in every sample on the track: a placeholder, not a measurement (a pose log needs no error "
                         "column: drop it)");
    }
  }
  return run;
}

}  // namespace

AlignedRun align_telemetry(const TelemetryTable& log, const Track& track, const AlignOptions& opt, const std::string& source) {
  return align_columns(log, nullptr, track, opt, source);
}

AlignedRun align_telemetry(TelemetryTable&& log, const Track& track, const AlignOptions& opt, const std::string& source) {
  return align_columns(log, &log, track, opt, source);
}

}  // namespace magnav
