// Every number the firmware uses, in one plain struct with defaults for the paper's
// robot. kParamTable declares each field's JSON path, unit and valid range: the host
// loads JSON through it, and validate_params() checks a struct against it on the robot
// (parameters from flash) as well as on the host.
#pragma once

#include <cstddef>
#include <cstdint>

namespace magnav::fw {

inline constexpr int kMaxHallChannels = 8;
inline constexpr int kIrChannels = 2;
inline constexpr int kMaxRouteEntries = 8;

enum class Modality : int32_t { hall = 0, ir = 1 };
enum class HallMode : int32_t { raw = 0, calibrated = 1 };
// What the telemetry logs as the estimate: the one the robot steers on, or the paper's
// printed E_pos from the raw voltages (HallMode::raw) computed beside it.
enum class HallLogged : int32_t { steering = 0, raw = 1 };
enum class SteeringSchedule : int32_t { fixed = 0, error = 1, speed = 2 };

struct GeometryParams {
  float wheel_radius_mm = 42.0f;
  float track_width_mm = 180.0f;
};

struct MotorParams {
  int32_t full_steps_per_rev = 200;
  int32_t microsteps = 16;  // A4988 MS1..MS3 all high
  float max_step_rate_sps = 12000.0f;
  float forward_sign = 1.0f;  // -1 when the motors are wired the other way round
};

struct ImuParams {
  float accel_lsb_per_g = 16384.0f;  // +-2 g
  float gyro_lsb_per_dps = 131.0f;   // +-250 deg/s
  float axis_sign = 1.0f;            // -1: the robot drives toward its other end
  int32_t fail_ticks = 3;            // consecutive read failures before drivers go off
};

struct EstimationParams {
  float filter_tau_s = 1.0f;
  float disarmed_tau_s = 0.1f;  // while not balancing: follow the accelerometer quickly
  // Share of the commanded wheel acceleration removed from the accelerometer before it
  // is read as tilt. Without it the filter drifts toward the "apparent vertical" while the
  // robot accelerates, which softens the balance loop at low frequency.
  float accel_compensation = 1.0f;
  int32_t calib_samples = 200;
  float calib_still_gyro_dps = 2.0f;
  float calib_still_accel_g = 0.05f;
  float bias_track_tau_s = 60.0f;
  float bias_track_max_rate_dps = 5.0f;  // track only while |rate| is below this
  // 1: the accelerometer's tilt averaged over the start-up calibration, while the robot is
  // held upright, is taken as zero (the board's mounting tilt trimmed out); 0: not levelled.
  int32_t level_at_start = 0;
};

struct BalanceParams {
  float rate_hz = 200.0f;
  float kp_mm_s2_per_deg = 220.0f;  // wheel acceleration per degree of pitch error
  float kd_mm_s2_per_dps = 22.0f;   // ... per deg/s of pitch rate
  float max_accel_mm_s2 = 4000.0f;
  float max_speed_mm_s = 700.0f;
  float speed_kp_deg_per_mm_s = 0.02f;
  float speed_ki_deg_per_mm = 0.005f;
  float speed_filter_tau_s = 0.1f;
  float max_tilt_deg = 8.0f;
  float cruise_speed_mm_s = 140.0f;
  float cruise_accel_mm_s2 = 150.0f;  // ramp of the commanded speed
  // A change of cruise speed once the odometry reaches cruise_step_at_mm (0: none), to
  // cruise_step_speed_mm_s: a run that speeds up or slows down part way.
  float cruise_step_at_mm = 0.0f;
  float cruise_step_speed_mm_s = 0.0f;
  float pitch_offset_deg = 0.0f;  // balance point of the chassis
};

struct SafetyParams {
  float fall_deg = 45.0f;
  float rearm_deg = 5.0f;
  float rearm_time_s = 0.5f;
  float line_lost_timeout_s = 0.5f;
  float steer_timeout_s = 0.1f;    // no steering command for this long ...
  float steer_decay_tau_s = 0.1f;  // ... and steering decays with this time constant
};

struct HallParams {
  int32_t channels = 5;
  // 9 mm pitch: the 15 mm strip at a 5 mm gap is ~13 mm wide at half height, and at this
  // pitch the clipped centroid is monotonic and within 0.8 mm (tests/test_firmware_estimators).
  float positions_mm[kMaxHallChannels] = {18.0f, 9.0f, 0.0f, -9.0f, -18.0f};  // +left
  int32_t mode = static_cast<int32_t>(HallMode::calibrated);
  int32_t logged = static_cast<int32_t>(HallLogged::steering);
  float adc_full_scale_v = 3.3f;
  int32_t adc_bits = 12;
  int32_t oversample = 8;  // conversions averaged per channel per tick
  float null_v[kMaxHallChannels] = {1.65f, 1.65f, 1.65f, 1.65f, 1.65f};
  float gain_per_v[kMaxHallChannels] = {4.0f, 4.0f, 4.0f, 4.0f, 4.0f};  // 1 / (peak - null)
  float noise_floor = 0.05f;                                            // normalised readings below this count as zero
  float present_threshold = 0.3f;                                       // strongest normalised reading for "line seen"
};

struct IrParams {
  float positions_mm[kIrChannels] = {6.5f, -6.5f};  // left module, right module
  int32_t line_level = 1;                           // input level that means "on the black line"
  float error_step_mm = 4.0f;                       // lateral error one state stands for
  float lost_states = 2.0f;                         // |state| held toward the last side while lost
  // The derivative of a three-level signal is a train of impulses, each a steering kick
  // that feeds the limit cycle; by default the IR loop steers on P (and I) only.
  int32_t use_derivative = 0;
};

struct SteeringParams {
  float rate_hz = 50.0f;
  float kp_mm_s_per_mm = 6.0f;
  float ki_mm_s_per_mm_s = 0.0f;
  float kd_mm_s_per_mm_per_s = 0.4f;
  float d_filter_tau_s = 0.03f;
  float max_mm_s = 250.0f;
  // Gain scheduling on the estimated error: kp near the line, rising linearly to
  // kp_far_mm_s_per_mm at |error| >= schedule_error_mm. A soft gain on the straights
  // passes less sensor noise to the wheels; a stiff one in the corners cuts the overshoot.
  int32_t schedule = static_cast<int32_t>(SteeringSchedule::fixed);
  float kp_far_mm_s_per_mm = 6.0f;
  float schedule_error_mm = 10.0f;
  // Gain scheduling on the measured speed (the balance task's ground-speed estimate):
  // kp = kp_mm_s_per_mm * v / schedule_speed_mm_s, kd as set. The lateral error obeys
  // de/ds = heading error and d(heading)/ds = steer / (v d) along the path s, so a steer
  // command of kp e + kd de/dt gives a path whose shape is the same at every speed only
  // when kp grows with v and kd stays put; with fixed gains the curve's steady error grows
  // as v / kp. The scale is held within [speed_scale_min, speed_scale_max]: a bound on
  // the gain whatever the speed estimate says (standing still, a wheel slipping).
  float schedule_speed_mm_s = 130.0f;
  float speed_scale_min = 0.5f;
  float speed_scale_max = 2.5f;
};

// What to do after each RFID tag of a route, in the order the route meets them.
enum class RouteAction : int32_t { centre = 0, left = 1, right = 2, stop = 3 };

struct RouteParams {
  int32_t entries = 0;  // 0: no route, the line followed as it comes (the paper's robot)
  // Tag ids, actions (RouteAction) and each tag's arc length along the route (odometry is
  // set to it when the tag is read: absolute localisation), as floats for the table's
  // arrays (ids below 2^24 are exact).
  float tag_id[kMaxRouteEntries] = {};
  float action[kMaxRouteEntries] = {};
  float tag_s_mm[kMaxRouteEntries] = {};
  // Odometry this far past the next tag's place without a read: the read was missed, and
  // its action is taken on dead reckoning.
  float miss_margin_mm = 60.0f;
};

struct FirmwareParams {
  int32_t modality = static_cast<int32_t>(Modality::hall);
  GeometryParams geometry;
  MotorParams motor;
  ImuParams imu;
  EstimationParams estimation;
  BalanceParams balance;
  SafetyParams safety;
  HallParams hall;
  IrParams ir;
  SteeringParams steering;
  RouteParams route;
};

enum class ParamType : uint8_t { real, integer, choice, real_array };

// One row of the parameter table. `choices` lists a choice's names, '|'-separated, in
// enum order; `length_of` names the integer field that sets a real_array's length.
struct ParamSpec {
  const char* path;
  const char* unit;
  ParamType type;
  float min;
  float max;
  const char* choices;
  float* (*real)(FirmwareParams&);
  int32_t* (*integer)(FirmwareParams&);
  int32_t (*length)(const FirmwareParams&);
};

const ParamSpec* param_table(std::size_t* count);

// Checks every field against the table. On failure writes "path: why" into `why`
// (truncated to `why_size`) and returns false. No heap, no exceptions.
bool validate_params(const FirmwareParams& p, char* why, std::size_t why_size);

// The proportional steering gain for an estimated error of error_mm at a measured forward
// speed of speed_mm_s, per the schedule.
float steering_kp(const SteeringParams& s, float error_mm, float speed_mm_s);

// Microsteps per millimetre of wheel travel.
float steps_per_mm(const FirmwareParams& p);

}  // namespace magnav::fw
