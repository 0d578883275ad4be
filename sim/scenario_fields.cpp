#include "sim/scenario_fields.hpp"

#include <vector>

namespace magnav::sim {

namespace {

using S = ScenarioSpec;
using B = Bounds;

const B pos = B::positive(), nn = B::non_negative();
B range(double lo, double hi) { return B::closed(lo, hi); }

// Each row: path, unit, bounds, the member. Help is "" here: docs/formats.md says what the
// groups are, and a field's path and unit name it.
#define FIELD(path, unit, bounds, member) \
  ScenarioField { path, unit, bounds, "", field_of<S>(MAGNAV_MEMBER(member)) }
#define REAL(path, unit, bounds, member) FIELD(path, unit, bounds, member)
#define INT(path, lo, hi, member) FIELD(path, "", range(lo, hi), member)
#define BOOL(path, member) FIELD(path, "", {}, member)
#define TEXT(path, member) FIELD(path, "", {}, member)
#define ARRAY(path, unit, bounds, member, count)                                                  \
  ScenarioField {                                                                                 \
    path, unit, bounds, "", array_of<S>([](auto& s) { return std::span(s.member).first(count); }) \
  }

// Ranges are physical plausibility, wide enough for studies, narrow enough to catch a unit
// mistake (metres for millimetres).
std::vector<ScenarioField> make_table() {
  return {
      TEXT("name", name),
      REAL("physics_rate_hz", "Hz", range(100, 20000), physics_rate_hz),
      REAL("initial_pitch_sigma_deg", "deg", range(0, 10), initial_pitch_sigma_deg),
      REAL("hold_time_max_s", "s", range(0.1, 60), hold_time_max_s),
      REAL("start_s_mm", "mm", nn, start_s_mm),
      INT("route_end_tag", 0, 1 << 30, route_end_tag),
      INT("seed", 0, 9007199254740992.0, seed),

      TEXT("robot.name", robot.name),
      BOOL("robot.calibrate_hall", robot.calibrate_hall),
      REAL("robot.plant.body_mass_kg", "kg", pos, robot.plant.body_mass_kg),
      REAL("robot.plant.com_height_m", "m", range(-0.5, 0.5), robot.plant.com_height_m),
      REAL("robot.plant.pitch_inertia_kg_m2", "kg m^2", pos, robot.plant.pitch_inertia_kg_m2),
      REAL("robot.plant.roll_inertia_kg_m2", "kg m^2", pos, robot.plant.roll_inertia_kg_m2),
      REAL("robot.plant.yaw_inertia_kg_m2", "kg m^2", pos, robot.plant.yaw_inertia_kg_m2),
      REAL("robot.plant.wheel_mass_kg", "kg", pos, robot.plant.wheel_mass_kg),
      REAL("robot.plant.wheel_radius_m", "m", range(0.005, 0.5), robot.plant.wheel_radius_m),
      REAL("robot.plant.wheel_inertia_kg_m2", "kg m^2", pos, robot.plant.wheel_inertia_kg_m2),
      REAL("robot.plant.track_width_m", "m", range(0.02, 2.0), robot.plant.track_width_m),
      REAL("robot.plant.gravity_m_s2", "m/s^2", pos, robot.plant.gravity_m_s2),
      REAL("robot.plant.wheel_radius_mismatch", "(r_right - r_left) / r", range(-0.05, 0.05),
           robot.plant.wheel_radius_mismatch),

      INT("robot.stepper.full_steps_per_rev", 24, 400, robot.stepper.full_steps_per_rev),
      INT("robot.stepper.microsteps", 1, 256, robot.stepper.microsteps),
      REAL("robot.stepper.holding_torque_nm", "N m", pos, robot.stepper.holding_torque_nm),
      REAL("robot.stepper.corner_speed_rad_s", "rad/s", pos, robot.stepper.corner_speed_rad_s),
      REAL("robot.stepper.damping_nm_s", "N m s", nn, robot.stepper.damping_nm_s),
      INT("robot.stepper.rotor_teeth", 1, 200, robot.stepper.rotor_teeth),
      REAL("robot.stepper.free_drag_nm_s", "N m s", nn, robot.stepper.free_drag_nm_s),
      REAL("robot.stepper.microstep_error_full_steps", "full steps", range(0, 0.5),
           robot.stepper.microstep_error_full_steps),

      REAL("robot.geometry.lookahead_mm", "mm", range(0, 500), robot.geometry.lookahead_mm),
      REAL("robot.geometry.mount_height_mm", "mm", pos, robot.geometry.mount_height_mm),
      INT("robot.geometry.hall_channels", 2, fw::kMaxHallChannels, robot.geometry.hall_channels),
      ARRAY("robot.geometry.hall_positions_mm", "mm, +left", range(-300, 300), robot.geometry.hall_positions_mm,
            static_cast<std::size_t>(s.robot.geometry.hall_channels)),
      ARRAY("robot.geometry.ir_positions_mm", "mm, +left", range(-300, 300), robot.geometry.ir_positions_mm, 2),

      REAL("robot.imu.height_m", "m", range(-0.5, 0.5), robot.imu.height_m),
      REAL("robot.imu.gyro_noise_dps_rthz", "deg/s/sqrt(Hz)", nn, robot.imu.gyro_noise_dps_rthz),
      REAL("robot.imu.gyro_bias_sigma_dps", "deg/s", nn, robot.imu.gyro_bias_sigma_dps),
      REAL("robot.imu.gyro_bias_walk_dps_rts", "deg/s/sqrt(s)", nn, robot.imu.gyro_bias_walk_dps_rts),
      REAL("robot.imu.gyro_g_sensitivity_dps_per_g", "deg/s/g", nn, robot.imu.gyro_g_sensitivity_dps_per_g),
      REAL("robot.imu.accel_noise_g_rthz", "g/sqrt(Hz)", nn, robot.imu.accel_noise_g_rthz),
      REAL("robot.imu.vibration_g_rms", "g", nn, robot.imu.vibration_g_rms),
      REAL("robot.imu.dlpf_hz", "Hz", range(1, 1000), robot.imu.dlpf_hz),
      REAL("robot.imu.accel_lsb_per_g", "LSB/g", pos, robot.imu.accel_lsb_per_g),
      REAL("robot.imu.gyro_lsb_per_dps", "LSB/(deg/s)", pos, robot.imu.gyro_lsb_per_dps),
      REAL("robot.imu.read_failure_probability", "", range(0, 1), robot.imu.read_failure_probability),
      REAL("robot.imu.mount_pitch_deg", "deg", range(-10, 10), robot.imu.mount_pitch_deg),
      REAL("robot.imu.accel_cross_axis", "", range(-0.1, 0.1), robot.imu.accel_cross_axis),

      REAL("robot.hall.supply_v", "V", range(2.5, 6), robot.hall.supply_v),
      REAL("robot.hall.sensitivity_mv_per_g_5v", "mV/G", pos, robot.hall.sensitivity_mv_per_g_5v),
      REAL("robot.hall.sensitivity_spread", "", range(0, 0.5), robot.hall.sensitivity_spread),
      REAL("robot.hall.null_spread_v", "V", nn, robot.hall.null_spread_v),
      REAL("robot.hall.noise_v_rms", "V", nn, robot.hall.noise_v_rms),
      REAL("robot.hall.adc_full_scale_v", "V", pos, robot.hall.adc_full_scale_v),
      REAL("robot.hall.adc_gain_error_sigma", "", range(0, 0.5), robot.hall.adc_gain_error_sigma),
      REAL("robot.hall.adc_inl_v", "V", nn, robot.hall.adc_inl_v),
      REAL("robot.hall.adc_knee_v", "V", pos, robot.hall.adc_knee_v),
      REAL("robot.hall.adc_noise_counts", "counts", nn, robot.hall.adc_noise_counts),
      INT("robot.hall.adc_bits", 8, 16, robot.hall.adc_bits),

      REAL("robot.tag_reader.range_mm", "mm", range(1, 200), robot.tag_reader.range_mm),
      REAL("robot.tag_reader.miss_probability", "", range(0, 1), robot.tag_reader.miss_probability),
      REAL("robot.tag_reader.forward_mm", "mm", range(-300, 300), robot.tag_reader.forward_mm),
      REAL("robot.ir.footprint_sigma_mm", "mm", pos, robot.ir.footprint_sigma_mm),
      REAL("robot.ir.white_current_ma", "mA", pos, robot.ir.white_current_ma),
      REAL("robot.ir.floor_reflectance", "", range(0.01, 1), robot.ir.floor_reflectance),
      REAL("robot.ir.tape_reflectance", "", range(0, 1), robot.ir.tape_reflectance),
      REAL("robot.ir.ambient_direct_ma_per_klux", "mA/klux", nn, robot.ir.ambient_direct_ma_per_klux),
      REAL("robot.ir.ambient_reflected_ma_per_klux", "mA/klux", nn, robot.ir.ambient_reflected_ma_per_klux),
      REAL("robot.ir.pullup_kohm", "kOhm", pos, robot.ir.pullup_kohm),
      REAL("robot.ir.supply_v", "V", range(2.5, 6), robot.ir.supply_v),
      REAL("robot.ir.vce_sat_v", "V", nn, robot.ir.vce_sat_v),
      REAL("robot.ir.threshold_v", "V", pos, robot.ir.threshold_v),
      REAL("robot.ir.threshold_spread_v", "V", nn, robot.ir.threshold_spread_v),
      REAL("robot.ir.hysteresis_v", "V", nn, robot.ir.hysteresis_v),
      REAL("robot.ir.noise_v_rms", "V", nn, robot.ir.noise_v_rms),

      BOOL("robot.scheduler.dual_core", robot.scheduler.dual_core),
      REAL("robot.scheduler.balance_exec_us", "us", range(1, 4900), robot.scheduler.balance_exec_us),
      REAL("robot.scheduler.balance_exec_jitter_us", "us", nn, robot.scheduler.balance_exec_jitter_us),
      REAL("robot.scheduler.nav_exec_base_us", "us", nn, robot.scheduler.nav_exec_base_us),
      REAL("robot.scheduler.adc_conversion_us", "us", nn, robot.scheduler.adc_conversion_us),
      REAL("robot.scheduler.ir_read_us", "us", nn, robot.scheduler.ir_read_us),
      REAL("robot.scheduler.release_jitter_us", "us", nn, robot.scheduler.release_jitter_us),
      REAL("robot.scheduler.nav_exec_override_us", "us", range(0, 19000), robot.scheduler.nav_exec_override_us),

      REAL("environment.strip.remanence_t", "T", range(0, 2), environment.strip.remanence_t),
      REAL("environment.strip.thickness_mm", "mm", pos, environment.strip.thickness_mm),
      REAL("environment.strip.corner_radius_mm", "mm", range(0, 1000), environment.strip.corner_radius_mm),
      REAL("environment.strip.joint_gap_mm", "mm", range(0, 100), environment.strip.joint_gap_mm),
      REAL("environment.strip.width_mm", "mm", (B{.gt = 0.0, .le = 200.0}), environment.strip_width_mm),
      BOOL("environment.light_zones_enabled", environment.light_zones_enabled),
      REAL("environment.light_zone_lux", "lux", range(0, 1e6), environment.light_zone_lux),
      REAL("environment.ambient_lux", "lux", range(0, 1e6), environment.ambient_lux),
      REAL("environment.floor.roughness_slip_rms", "", range(0, 0.05), environment.floor.roughness_slip_rms),
      REAL("environment.floor.roughness_length_mm", "mm", range(1, 1000), environment.floor.roughness_length_mm),

      REAL("end.time_limit_s", "s", range(0.1, 3600), end.time_limit_s),
      REAL("end.lost_threshold_mm", "mm", pos, end.rule.lost_threshold_mm),
      REAL("end.lost_time_s", "s", nn, end.rule.lost_time_s),
      REAL("end.after_loss_s", "s", nn, end.after_loss_s),
      REAL("end.after_end_s", "s", nn, end.after_end_s),
      REAL("end.fall_deg", "deg", range(1, 90), end.rule.fall_deg),

      REAL("trace.start_s", "s", nn, trace.start_s),
      REAL("trace.duration_s", "s", range(0, 60), trace.duration_s),
  };
}

#undef FIELD
#undef REAL
#undef INT
#undef BOOL
#undef TEXT
#undef ARRAY

}  // namespace

std::span<const ScenarioField> scenario_fields() {
  static const std::vector<ScenarioField> table = make_table();
  return table;
}

}  // namespace magnav::sim
