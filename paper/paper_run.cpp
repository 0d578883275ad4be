#include "paper/paper_run.hpp"

namespace magnav::paper {

render::RobotLook robot_look_of(const sim::Scenario& sc) {
  render::RobotLook k;
  k.wheel_radius_mm = sc.spec.robot.plant.wheel_radius_m * 1000;
  k.track_width_mm = sc.spec.robot.plant.track_width_m * 1000;
  k.lookahead_mm = sc.spec.robot.geometry.lookahead_mm;
  k.sensor_height_mm = sc.spec.robot.geometry.mount_height_mm;
  k.com_height_mm = sc.spec.robot.plant.com_height_m * 1000;
  k.imu_height_mm = sc.spec.robot.imu.height_m * 1000;
  k.magnetic = sc.spec.robot.firmware.modality == static_cast<int32_t>(fw::Modality::hall);
  const sim::SensorGeometry& g = sc.spec.robot.geometry;
  k.hall_positions_mm.assign(g.hall_positions_mm, g.hall_positions_mm + g.hall_channels);
  k.ir_positions_mm.assign(g.ir_positions_mm, g.ir_positions_mm + 2);
  return k;
}

render::RunPlayback playback_of(const sim::Scenario& sc, const TelemetryTable& t, const AlignedRun& aligned) {
  render::RunPlayback p;
  p.name = sc.spec.name;
  p.track = sc.track;
  if (!sc.layout.branches.empty()) p.floor = sc.layout;  // the route's strip and the others
  p.look = robot_look_of(sc);
  p.magnetic_strip = p.look.magnetic;
  const double steps_per_rev =
      static_cast<double>(sc.spec.robot.stepper.full_steps_per_rev * sc.spec.robot.stepper.microsteps);
  p.poses = render::poses_from_telemetry(t, steps_per_rev);
  const auto* time = t.column(TelemetryColumn::t_s);
  const auto* sx = t.column(TelemetryColumn::sx_mm);
  const auto* sy = t.column(TelemetryColumn::sy_mm);
  const auto* e_true = t.column(TelemetryColumn::e_true_mm);
  if (time) p.t_s.assign(time->begin(), time->end());
  if (sx && sy) {
    for (std::size_t i = 0; i < sx->size(); ++i) p.sensor_mm.push_back({(*sx)[i], (*sy)[i]});
  }
  if (e_true) p.error_mm.assign(e_true->begin(), e_true->end());
  if (const auto* c = t.column(TelemetryColumn::line_state)) p.line_state.assign(c->begin(), c->end());
  if (const auto* c = t.column(TelemetryColumn::line_lost)) p.line_lost.assign(c->begin(), c->end());
  p.s_mm.assign(aligned.s_mm.begin(), aligned.s_mm.end());
  return p;
}

}  // namespace magnav::paper
