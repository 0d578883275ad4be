#include "sim/line_sensors.hpp"

#include "firmware/hall_estimator.hpp"
#include "sim/strip_field.hpp"

namespace magnav::sim {

LineSensors::LineSensors(const RobotModel& robot, const StripParams& strip, const Track& layout, const Rng& rng)
    : geometry_(robot.geometry), strip_(strip), layout_(layout) {
  hall_.init(robot.hall, robot.geometry.hall_channels, rng.fork(2));
  ir_[0].init(robot.ir, rng.fork(3));
  ir_[1].init(robot.ir, rng.fork(4));
}

void LineSensors::sample(const RobotPhysics& physics, fw::Modality modality) {
  const SensorGeometry& g = geometry_;
  if (modality == fw::Modality::hall) {
    double gauss[fw::kMaxHallChannels] = {};
    for (int i = 0; i < g.hall_channels; ++i) {
      const MountedPoint m = physics.mounted(g.lookahead_mm, g.hall_positions_mm[i]);
      gauss[i] = track_strip_bz_gauss(strip_, layout_, m.floor, m.height_mm - strip_.thickness_mm, &hall_piece_[i]);
    }
    hall_.set_fields(gauss);
  } else {
    uint32_t bits = 0;
    for (int i = 0; i < 2; ++i) {
      const MountedPoint m = physics.mounted(g.lookahead_mm, g.ir_positions_mm[i]);
      const double u = distance_to_centreline_mm(layout_, m.floor, ir_piece_[i]);
      if (ir_[i].update(u, layout_.line_width_mm, illuminance_lux(layout_, m.floor))) bits |= 1u << i;
    }
    ir_bits_ = bits;
  }
}

bool LineSensors::calibrate_hall(fw::HallParams& hall) {
  fw::HallCalibrator cal;
  const int n = geometry_.hall_channels;
  cal.start(n);
  const double v_per_count = hall.adc_full_scale_v / static_cast<double>((1 << hall.adc_bits) - 1);
  auto sample = [&](auto&& each) {
    uint16_t counts[fw::kMaxHallChannels];
    float volts[fw::kMaxHallChannels];
    hall_.convert(counts);
    for (int i = 0; i < n; ++i) volts[i] = static_cast<float>(counts[i] * v_per_count);
    each(volts);
  };
  double zero[fw::kMaxHallChannels] = {};
  hall_.set_fields(zero);
  for (int k = 0; k < 64; ++k) sample([&](const float* v) { cal.add_null_sample(v); });
  const double h = geometry_.mount_height_mm - strip_.thickness_mm;
  for (double u = -45.0; u <= 45.0; u += 0.5) {
    double gauss[fw::kMaxHallChannels];
    for (int i = 0; i < n; ++i) gauss[i] = strip_bz_gauss(strip_, geometry_.hall_positions_mm[i] - u, h);
    hall_.set_fields(gauss);
    for (int k = 0; k < 4; ++k) sample([&](const float* v) { cal.add_sweep_sample(v); });
  }
  return cal.finish(hall);
}

}  // namespace magnav::sim
