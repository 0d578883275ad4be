// One manoeuvre two physics engines can both run, for comparing them at equal accuracy
// (scripts/bench.sh): the paper robot's plant (sim/plant.hpp's defaults) let go at rest
// tilted 3 degrees forward, balanced, driven up to 0.2 m/s and turned through 90 degrees,
// 10 s in all. The same controller closes the loop on both sides, from what each engine's
// state says (pitch, its rate, the wheels' mean rate, heading, yaw rate), its torques held
// over each step as a motor driver holds its command.
//
// Each engine is measured against itself: its trajectory at a step h, sampled every 10 ms,
// against its own run at 0.1 ms (the reference). Its error at h is the largest pitch
// difference (degrees) and the largest distance between the axle positions (mm) over the
// samples. The tolerance is declared here, from what the analysis resolves, not chosen after
// the sweep: 0.1 mm of position (a tenth of the millimetre-scale deviations the analysis
// scores, which it reports to 0.01 mm) and 0.05 degrees of pitch (a tenth of the 0.5 degree
// tilt the firmware's balance loop holds to). An engine's equal-accuracy step is the largest
// step of the sweep whose error is within both, and there each is timed.
//
// A program built on this header takes
//   PROGRAM sweep                    the steps, each one's errors, and the equal-accuracy step
//   PROGRAM run STEP_MS RUNS         the manoeuvre at STEP_MS, RUNS times after one warm-up
//                                    run not counted (RUNS 0: once, cold, as a whole process
//                                    does); prints "... stepping MEDIAN ms"
//   PROGRAM trace STEP_MS            the samples at STEP_MS, "t_s x_m y_m pitch_deg" a line
//                                    (bench.sh compares the two engines' paths)
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace magnav::bench {

// What the controller reads from an engine's state, in SI units.
struct TwipObservation {
  double x_m = 0, y_m = 0;  // axle centre on the floor
  double heading_rad = 0, yaw_rate_rad_s = 0;
  double pitch_rad = 0, pitch_rate_rad_s = 0;  // > 0 leans forward
  double wheel_rate_rad_s = 0;                 // the wheels' mean absolute rate (phi')
};

struct WheelTorques {
  double left_n_m = 0, right_n_m = 0;
};

inline constexpr double kManoeuvreSeconds = 10.0;
inline constexpr double kInitialTiltRad = 3.0 * 3.14159265358979323846 / 180.0;
inline constexpr double kControlSeconds = 0.005;  // the firmware's 200 Hz balance loop
inline constexpr double kSampleSeconds = 0.010;
inline constexpr double kReferenceStepSeconds = 0.0001;
inline constexpr double kPositionToleranceMm = 0.1;
inline constexpr double kPitchToleranceDeg = 0.05;
// The steps swept, in ms: each divides the 10 ms sample period, so every engine is sampled
// at the same instants, and all but 2 ms divide the 5 ms control period. 2 ms is MuJoCo's
// default step (the loop's ticks then fall inside steps, and take effect at the next step
// start: a timing error of up to a step that belongs to the step); 5 ms is magnav's (its
// simulator's 200 Hz physics). The equal-accuracy step is chosen among those that divide
// the control period.
inline const std::vector<double>& manoeuvre_steps_ms() {
  static const std::vector<double> steps = {0.25, 0.5, 1.0, 1.25, 2.0, 2.5, 5.0};
  return steps;
}
inline bool step_divides_control_period(double ms) {
  const double n = kControlSeconds * 1000 / ms;
  return std::fabs(n - std::round(n)) < 1e-9;
}

// The references the loop tracks at time t: forward speed ramps to 0.2 m/s over 2 s from
// t = 1 s; the heading turns 90 degrees left over 2 s from t = 4 s (smooth ramps: a step
// in a reference would make the error at a coarse step a matter of where the step falls).
inline double smooth_ramp(double t, double start_s, double length_s) {
  const double u = std::clamp((t - start_s) / length_s, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}
inline double reference_speed_m_s(double t) { return 0.2 * smooth_ramp(t, 1.0, 2.0); }
inline double reference_heading_rad(double t) { return 0.5 * 3.14159265358979323846 * smooth_ramp(t, 4.0, 2.0); }

// The loop: an LQR of the plant linearised upright (states pitch, pitch rate and the wheels'
// rate error; weights 10, 0.1, 0.5 on them and 100 on the summed torque; closed-loop poles
// -63, -8.8 and -6.9 /s), and a PD on heading (poles -10.6 +- 4.7i /s). The gains were
// computed once, offline, from sim/plant.hpp's default parameters.
inline WheelTorques manoeuvre_torques(const TwipObservation& o, double t, double wheel_radius_m) {
  const double wheel_rate_error = o.wheel_rate_rad_s - reference_speed_m_s(t) / wheel_radius_m;
  const double sum = 2.463 * o.pitch_rad + 0.2861 * o.pitch_rate_rad_s + 0.0707 * wheel_rate_error;
  const double diff = 0.3162 * (reference_heading_rad(t) - o.heading_rad) - 0.0499 * o.yaw_rate_rad_s;
  return {0.5 * (sum - diff), 0.5 * (sum + diff)};
}

struct ManoeuvreSample {
  double x_m, y_m, pitch_rad;
};

// Runs the manoeuvre on `engine` at `step_s`. Engine: reset() (rest, tilted by
// kInitialTiltRad), observe() -> TwipObservation, step(step_s, WheelTorques). The loop runs
// at kControlSeconds: its torques are computed at the first step start at or after each
// tick (at the tick itself where the step divides the period) and held until the next.
template <class Engine>
std::vector<ManoeuvreSample> run_manoeuvre(Engine& engine, double step_s, double wheel_radius_m) {
  const long steps = std::lround(kManoeuvreSeconds / step_s), per_sample = std::lround(kSampleSeconds / step_s);
  std::vector<ManoeuvreSample> samples;
  samples.reserve(static_cast<std::size_t>(steps / per_sample + 1));
  engine.reset();
  long tick = -1;
  WheelTorques held;
  for (long k = 0; k <= steps; ++k) {
    const TwipObservation o = engine.observe();
    if (k % per_sample == 0) samples.push_back({o.x_m, o.y_m, o.pitch_rad});
    if (k == steps) break;
    // The tick this step starts in (a hair of slack for the rounding of k * step_s).
    const long now = static_cast<long>(std::floor((static_cast<double>(k) * step_s + 1e-9 * step_s) / kControlSeconds));
    if (now != tick)
      tick = now, held = manoeuvre_torques(o, static_cast<double>(tick) * kControlSeconds, wheel_radius_m);
    engine.step(step_s, held);
  }
  return samples;
}

struct ManoeuvreError {
  double position_mm = 0, pitch_deg = 0;
  bool within_tolerance() const { return position_mm <= kPositionToleranceMm && pitch_deg <= kPitchToleranceDeg; }
};

inline ManoeuvreError manoeuvre_error(const std::vector<ManoeuvreSample>& run,
                                      const std::vector<ManoeuvreSample>& ref) {
  ManoeuvreError e;
  const std::size_t n = std::min(run.size(), ref.size());
  for (std::size_t i = 0; i < n; ++i) {
    e.position_mm = std::fmax(e.position_mm, 1000.0 * std::hypot(run[i].x_m - ref[i].x_m, run[i].y_m - ref[i].y_m));
    e.pitch_deg =
        std::fmax(e.pitch_deg, std::fabs(run[i].pitch_rad - ref[i].pitch_rad) * 180.0 / 3.14159265358979323846);
  }
  // A run that diverged (NaN) is as far off as can be.
  if (!(e.position_mm == e.position_mm) || !(e.pitch_deg == e.pitch_deg)) e.position_mm = e.pitch_deg = INFINITY;
  return e;
}

// The command line above, for `name` (the program) running `engine`.
template <class Engine>
int manoeuvre_main(const char* name, int argc, char** argv, Engine& engine, double wheel_radius_m) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "sweep" && argc == 2) {
    const std::vector<ManoeuvreSample> ref = run_manoeuvre(engine, kReferenceStepSeconds, wheel_radius_m);
    double equal_accuracy_ms = 0.0;
    bool all_within = true;
    std::printf("%s: reference step %g ms; tolerance %g mm, %g deg\n", name, kReferenceStepSeconds * 1000,
                kPositionToleranceMm, kPitchToleranceDeg);
    for (double ms : manoeuvre_steps_ms()) {
      const ManoeuvreError e = manoeuvre_error(run_manoeuvre(engine, ms / 1000, wheel_radius_m), ref);
      std::printf("step %g ms: position error %.4g mm, pitch error %.4g deg%s%s\n", ms, e.position_mm, e.pitch_deg,
                  e.within_tolerance() ? "" : " (outside the tolerance)",
                  step_divides_control_period(ms) ? "" : " (off the loop's ticks)");
      // The largest step within tolerance with every smaller step within it too: a step
      // that lands inside by chance past one that does not is not an accuracy to rely on.
      if (!step_divides_control_period(ms)) continue;
      all_within = all_within && e.within_tolerance();
      if (all_within) equal_accuracy_ms = ms;
    }
    std::printf("equal-accuracy step: %g ms\n", equal_accuracy_ms);
    return equal_accuracy_ms > 0 ? 0 : 1;
  }
  if (mode == "run" && argc == 4) {
    const double ms = std::atof(argv[2]);
    const int runs = std::atoi(argv[3]);
    const long per_sample = std::lround(kSampleSeconds / (ms / 1000));
    if (!(ms > 0) || runs < 0 || std::fabs(static_cast<double>(per_sample) * ms / 1000 - kSampleSeconds) > 1e-12) {
      std::fprintf(stderr, "%s: run wants a step in ms that divides %g ms and a count >= 0, got '%s' '%s'\n", name,
                   kSampleSeconds * 1000, argv[2], argv[3]);
      return 2;
    }
    auto time_one = [&] {
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<ManoeuvreSample> s = run_manoeuvre(engine, ms / 1000, wheel_radius_m);
      const double took = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      return std::make_pair(took, s.back());
    };
    std::vector<double> took;
    auto [first, last] = time_one();
    if (runs == 0) took.push_back(first);
    for (int i = 0; i < runs; ++i) took.push_back(time_one().first);
    std::sort(took.begin(), took.end());
    const std::size_t n = took.size();
    const double median = n % 2 ? took[n / 2] : 0.5 * (took[n / 2 - 1] + took[n / 2]);
    std::printf("%s: %ld steps of %g ms, ends at (%.4f, %.4f) m, pitch %.4f deg; stepping %.4f ms\n", name,
                std::lround(kManoeuvreSeconds / (ms / 1000)), ms, last.x_m, last.y_m,
                last.pitch_rad * 180.0 / 3.14159265358979323846, median);
    return 0;
  }
  if (mode == "trace" && argc == 3 && std::atof(argv[2]) > 0) {
    const std::vector<ManoeuvreSample> s = run_manoeuvre(engine, std::atof(argv[2]) / 1000, wheel_radius_m);
    for (std::size_t i = 0; i < s.size(); ++i)
      std::printf("%.3f %.9f %.9f %.9f\n", static_cast<double>(i) * kSampleSeconds, s[i].x_m, s[i].y_m,
                  s[i].pitch_rad * 180.0 / 3.14159265358979323846);
    return 0;
  }
  std::fprintf(stderr, "usage: %s sweep | %s run STEP_MS RUNS | %s trace STEP_MS\n", name, name, name);
  return 2;
}

}  // namespace magnav::bench
