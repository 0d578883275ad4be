#include "sim/telemetry_recorder.hpp"

#include <cmath>

namespace magnav::sim {

namespace {
// The nearest multiple of 1e-4 (ties to even), without a libm call per value: adding and
// taking away 1.5 * 2^52 leaves no fraction bits. Values past 2^51 / 1e4 (2e11) are kept.
double round_to_four_decimals(double x) {
  constexpr double kRound = 0x1.8p52;
  const double scaled = x * 1e4;
  if (!(std::fabs(scaled) < 0x1p51)) return x;
  return ((scaled + kRound) - kRound) / 1e4;
}
}  // namespace

TelemetryRecorder::TelemetryRecorder(std::size_t expected_rows) {
  for (std::string_view name : kTelemetryColumns) table_.add_column(name);
  // Reserved, not populated: the reservation is for the time limit, a run uses a part.
  for (auto& c : table_.columns) c.reserve(expected_rows);
}

void TelemetryRecorder::record(double t_s, const fw::TelemetryRecord& r, const Truth& truth, double steps_lost) {
  using C = TelemetryColumn;
  const auto put = [&](C c, double v) {
    const double rounded = round_to_four_decimals(v);
    table_.columns[static_cast<std::size_t>(c)].push_back(rounded == 0.0 ? 0.0 : rounded);  // no -0
  };
  put(C::t_s, t_s);
  put(C::s_odom_mm, r.s_odom_mm);
  put(C::x_mm, truth.axle.x_mm);
  put(C::y_mm, truth.axle.y_mm);
  put(C::heading_rad, truth.heading);
  put(C::sx_mm, truth.sensor.x_mm);
  put(C::sy_mm, truth.sensor.y_mm);
  put(C::pitch_deg, r.pitch_deg);
  put(C::e_est_mm, r.e_est_mm);
  put(C::line_state, static_cast<double>(r.line_state));
  put(C::e_true_mm, truth.e_true_mm);
  put(C::pitch_true_deg, truth.pitch_deg);
  put(C::v_left_sps, r.step_rate_sps[0]);
  put(C::v_right_sps, r.step_rate_sps[1]);
  put(C::lux, truth.lux);
  put(C::line_lost, static_cast<double>(r.line_lost));
  put(C::steps_lost, steps_lost);
}

}  // namespace magnav::sim
