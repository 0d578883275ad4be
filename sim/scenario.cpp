#include "sim/scenario.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "core/json_reader.hpp"
#include "core/track_json.hpp"
#include "firmware/params_json.hpp"

namespace magnav::sim {

namespace {

namespace fs = std::filesystem;

// Reads an optional number into a field that already holds its default.
void opt(JsonObject& o, const char* key, double& field, const Bounds& b = {}) { field = o.number_or(key, field, b); }
void opt_int(JsonObject& o, const char* key, int& field, int lo, int hi) {
  if (o.has(key)) field = static_cast<int>(o.integer(key, lo, hi));
}

void read_plant(JsonObject o, PlantParams& p) {
  const Bounds pos = Bounds::positive();
  opt(o, "body_mass_kg", p.body_mass_kg, pos);
  opt(o, "com_height_m", p.com_height_m, Bounds::closed(-0.5, 0.5));
  opt(o, "pitch_inertia_kg_m2", p.pitch_inertia_kg_m2, pos);
  opt(o, "roll_inertia_kg_m2", p.roll_inertia_kg_m2, pos);
  opt(o, "yaw_inertia_kg_m2", p.yaw_inertia_kg_m2, pos);
  opt(o, "wheel_mass_kg", p.wheel_mass_kg, pos);
  opt(o, "wheel_radius_m", p.wheel_radius_m, Bounds::closed(0.005, 0.5));
  opt(o, "wheel_inertia_kg_m2", p.wheel_inertia_kg_m2, pos);
  opt(o, "track_width_m", p.track_width_m, Bounds::closed(0.02, 2.0));
  opt(o, "gravity_m_s2", p.gravity_m_s2, pos);
  o.finish();
}

void read_stepper(JsonObject o, StepperParams& p) {
  opt_int(o, "full_steps_per_rev", p.full_steps_per_rev, 24, 400);
  opt_int(o, "microsteps", p.microsteps, 1, 256);
  opt(o, "holding_torque_nm", p.holding_torque_nm, Bounds::positive());
  opt(o, "corner_speed_rad_s", p.corner_speed_rad_s, Bounds::positive());
  opt(o, "damping_nm_s", p.damping_nm_s, Bounds::non_negative());
  opt_int(o, "rotor_teeth", p.rotor_teeth, 1, 200);
  opt(o, "free_drag_nm_s", p.free_drag_nm_s, Bounds::non_negative());
  o.finish();
}

void read_positions(JsonObject& o, const char* key, double* out, int count) {
  if (auto arr = o.optional_array(key)) {
    if (static_cast<int>(arr->size()) != count) {
      arr->fail_here("expected " + std::to_string(count) + " positions (mm, +left)");
    }
    for (int i = 0; i < count; ++i) out[i] = arr->number(static_cast<std::size_t>(i), Bounds::closed(-300, 300));
  }
}

void read_geometry(JsonObject o, SensorGeometry& g) {
  opt(o, "lookahead_mm", g.lookahead_mm, Bounds::closed(0, 500));
  opt(o, "mount_height_mm", g.mount_height_mm, Bounds::positive());
  opt_int(o, "hall_channels", g.hall_channels, 2, fw::kMaxHallChannels);
  read_positions(o, "hall_positions_mm", g.hall_positions_mm, g.hall_channels);
  read_positions(o, "ir_positions_mm", g.ir_positions_mm, 2);
  o.finish();
}

void read_imu(JsonObject o, ImuParams& p) {
  const Bounds nn = Bounds::non_negative();
  opt(o, "height_m", p.height_m, Bounds::closed(-0.5, 0.5));
  opt(o, "gyro_noise_dps_rthz", p.gyro_noise_dps_rthz, nn);
  opt(o, "gyro_bias_sigma_dps", p.gyro_bias_sigma_dps, nn);
  opt(o, "gyro_bias_walk_dps_rts", p.gyro_bias_walk_dps_rts, nn);
  opt(o, "gyro_g_sensitivity_dps_per_g", p.gyro_g_sensitivity_dps_per_g, nn);
  opt(o, "accel_noise_g_rthz", p.accel_noise_g_rthz, nn);
  opt(o, "vibration_g_rms", p.vibration_g_rms, nn);
  opt(o, "dlpf_hz", p.dlpf_hz, Bounds::closed(1, 1000));
  opt(o, "accel_lsb_per_g", p.accel_lsb_per_g, Bounds::positive());
  opt(o, "gyro_lsb_per_dps", p.gyro_lsb_per_dps, Bounds::positive());
  opt(o, "read_failure_probability", p.read_failure_probability, Bounds::closed(0, 1));
  o.finish();
}

void read_hall(JsonObject o, HallSensorParams& p) {
  const Bounds nn = Bounds::non_negative();
  opt(o, "supply_v", p.supply_v, Bounds::closed(2.5, 6));
  opt(o, "sensitivity_mv_per_g_5v", p.sensitivity_mv_per_g_5v, Bounds::positive());
  opt(o, "sensitivity_spread", p.sensitivity_spread, Bounds::closed(0, 0.5));
  opt(o, "null_spread_v", p.null_spread_v, nn);
  opt(o, "noise_v_rms", p.noise_v_rms, nn);
  opt(o, "adc_full_scale_v", p.adc_full_scale_v, Bounds::positive());
  opt(o, "adc_gain_error_sigma", p.adc_gain_error_sigma, Bounds::closed(0, 0.5));
  opt(o, "adc_inl_v", p.adc_inl_v, nn);
  opt(o, "adc_knee_v", p.adc_knee_v, Bounds::positive());
  opt(o, "adc_noise_counts", p.adc_noise_counts, nn);
  opt_int(o, "adc_bits", p.adc_bits, 8, 16);
  o.finish();
}

void read_ir(JsonObject o, IrSensorParams& p) {
  const Bounds nn = Bounds::non_negative();
  opt(o, "footprint_sigma_mm", p.footprint_sigma_mm, Bounds::positive());
  opt(o, "white_current_ma", p.white_current_ma, Bounds::positive());
  opt(o, "floor_reflectance", p.floor_reflectance, Bounds::closed(0.01, 1));
  opt(o, "tape_reflectance", p.tape_reflectance, Bounds::closed(0, 1));
  opt(o, "ambient_direct_ma_per_klux", p.ambient_direct_ma_per_klux, nn);
  opt(o, "ambient_reflected_ma_per_klux", p.ambient_reflected_ma_per_klux, nn);
  opt(o, "pullup_kohm", p.pullup_kohm, Bounds::positive());
  opt(o, "supply_v", p.supply_v, Bounds::closed(2.5, 6));
  opt(o, "vce_sat_v", p.vce_sat_v, nn);
  opt(o, "threshold_v", p.threshold_v, Bounds::positive());
  opt(o, "threshold_spread_v", p.threshold_spread_v, nn);
  opt(o, "hysteresis_v", p.hysteresis_v, nn);
  opt(o, "noise_v_rms", p.noise_v_rms, nn);
  o.finish();
}

void read_scheduler(JsonObject o, SchedulerParams& p) {
  const Bounds nn = Bounds::non_negative();
  p.dual_core = o.boolean_or("dual_core", p.dual_core);
  opt(o, "balance_exec_us", p.balance_exec_us, Bounds::closed(1, 4900));
  opt(o, "balance_exec_jitter_us", p.balance_exec_jitter_us, nn);
  opt(o, "nav_exec_base_us", p.nav_exec_base_us, nn);
  opt(o, "adc_conversion_us", p.adc_conversion_us, nn);
  opt(o, "ir_read_us", p.ir_read_us, nn);
  opt(o, "release_jitter_us", p.release_jitter_us, nn);
  opt(o, "nav_exec_override_us", p.nav_exec_override_us, Bounds::closed(0, 19000));
  o.finish();
}

RobotModel read_robot(const nlohmann::json& j, const std::string& source) {
  RobotModel r;
  JsonObject o(j, source, "/robot");
  r.name = o.optional_string("name").value_or("robot");
  o.optional_string("description");
  if (auto s = o.optional_object("plant")) read_plant(*s, r.plant);
  if (auto s = o.optional_object("stepper")) read_stepper(*s, r.stepper);
  if (auto s = o.optional_object("geometry")) read_geometry(*s, r.geometry);
  if (auto s = o.optional_object("imu")) read_imu(*s, r.imu);
  if (auto s = o.optional_object("hall")) read_hall(*s, r.hall);
  if (auto s = o.optional_object("ir")) read_ir(*s, r.ir);
  if (auto s = o.optional_object("scheduler")) read_scheduler(*s, r.scheduler);
  r.calibrate_hall = o.boolean_or("calibrate_hall", true);
  if (o.has("firmware")) {
    o.object("firmware");  // marks it read; its keys are checked by the firmware table
    r.firmware = fw::firmware_params_from_json(j["firmware"], source, "/robot/firmware");
  }
  o.finish();
  if (r.firmware.hall.channels != r.geometry.hall_channels) {
    throw InputError(source + ": /robot/firmware/hall/channels: " + std::to_string(r.firmware.hall.channels) +
                     " channels, but the geometry has " + std::to_string(r.geometry.hall_channels));
  }
  return r;
}

}  // namespace

void merge_json(nlohmann::json& base, const nlohmann::json& patch) {
  if (!base.is_object() || !patch.is_object()) {
    base = patch;
    return;
  }
  for (auto it = patch.begin(); it != patch.end(); ++it) merge_json(base[it.key()], it.value());
}

nlohmann::json resolve_scenario_file(const std::string& path) {
  nlohmann::json doc = parse_json_file(path);
  if (!doc.is_object()) throw InputError(path + ": /: expected an object");
  const fs::path dir = fs::path(path).parent_path();
  auto relative = [&](const std::string& p) { return fs::path(p).is_absolute() ? p : (dir / p).lexically_normal().string(); };
  if (doc.contains("robot") && doc["robot"].is_string()) {
    std::string robot_path = relative(doc["robot"].get<std::string>());
    doc["robot_file"] = robot_path;
    doc["robot"] = parse_json_file(robot_path);
  }
  if (doc.contains("overrides")) {
    if (!doc["overrides"].is_object()) throw InputError(path + ": /overrides: expected an object");
    if (!doc.contains("robot")) doc["robot"] = nlohmann::json::object();
    merge_json(doc["robot"], doc["overrides"]);
    doc.erase("overrides");
  }
  if (doc.contains("track") && doc["track"].is_string()) doc["track"] = relative(doc["track"].get<std::string>());
  return doc;
}

Scenario scenario_from_resolved(const nlohmann::json& doc, const std::string& source) {
  Scenario sc;
  sc.source = source;
  JsonObject o(doc, source, "");
  sc.name = o.optional_string("name").value_or("scenario");
  o.optional_string("description");
  o.optional_string("robot_file");
  if (!o.has("robot")) o.fail("robot", "missing required key");
  o.object("robot");
  sc.robot = read_robot(doc["robot"], source);
  sc.track_source = o.string("track");
  sc.track = load_track_file(sc.track_source);
  sc.seed = static_cast<uint64_t>(o.integer("seed", 0, (1LL << 53)));
  opt(o, "physics_rate_hz", sc.physics_rate_hz, Bounds::closed(250, 20000));
  opt(o, "initial_pitch_sigma_deg", sc.initial_pitch_sigma_deg, Bounds::closed(0, 10));
  opt(o, "hold_time_max_s", sc.hold_time_max_s, Bounds::closed(0.1, 60));
  opt(o, "start_s_mm", sc.start_s_mm, Bounds::non_negative());
  double strip_width = -1.0;
  if (auto e = o.optional_object("environment")) {
    if (auto s = e->optional_object("strip")) {
      opt(*s, "remanence_t", sc.environment.strip.remanence_t, Bounds::closed(0, 2));
      opt(*s, "thickness_mm", sc.environment.strip.thickness_mm, Bounds::positive());
      strip_width = s->number_or("width_mm", -1.0, {.gt = 0.0, .le = 200.0});
      s->finish();
    }
    sc.environment.light_zones_enabled = e->boolean_or("light_zones_enabled", true);
    opt(*e, "light_zone_lux", sc.environment.light_zone_lux, {.ge = -1.0, .le = 1e6});
    opt(*e, "ambient_lux", sc.environment.ambient_lux, {.ge = -1.0, .le = 1e6});
    e->finish();
  }
  // The strip is as wide as the track's line unless the scenario says otherwise.
  sc.environment.strip.width_mm = strip_width > 0 ? strip_width : sc.track.line_width_mm;
  if (sc.start_s_mm >= sc.track.length_mm) o.fail("start_s_mm", "must lie on the track (shorter than its length)");
  if (auto e = o.optional_object("end")) {
    opt(*e, "time_limit_s", sc.end.time_limit_s, Bounds::closed(0.1, 3600));
    opt(*e, "lost_threshold_mm", sc.end.lost_threshold_mm, Bounds::positive());
    opt(*e, "lost_time_s", sc.end.lost_time_s, Bounds::non_negative());
    opt(*e, "after_loss_s", sc.end.after_loss_s, Bounds::non_negative());
    opt(*e, "fall_deg", sc.end.fall_deg, Bounds::closed(1, 90));
    e->finish();
  }
  if (auto t = o.optional_object("trace")) {
    opt(*t, "start_s", sc.trace.start_s, Bounds::non_negative());
    opt(*t, "duration_s", sc.trace.duration_s, Bounds::closed(0, 60));
    t->finish();
  }
  o.finish();
  // The environment edits the track's light, so every consumer sees the same world.
  if (!sc.environment.light_zones_enabled) sc.track.light_zones.clear();
  if (sc.environment.light_zone_lux >= 0) {
    for (LightZone& z : sc.track.light_zones) z.lux = sc.environment.light_zone_lux;
  }
  if (sc.environment.ambient_lux >= 0) sc.track.ambient_lux = sc.environment.ambient_lux;
  return sc;
}

Scenario load_scenario_file(const std::string& path) { return scenario_from_resolved(resolve_scenario_file(path), path); }

}  // namespace magnav::sim
