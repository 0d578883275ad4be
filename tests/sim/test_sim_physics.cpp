#include <cmath>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sim/floor_roughness.hpp"
#include "sim/hall_model.hpp"
#include "sim/imu_model.hpp"
#include "sim/ir_model.hpp"
#include "sim/plant.hpp"
#include "sim/rng.hpp"
#include "sim/stepper.hpp"
#include "sim/strip_field.hpp"

namespace magnav::sim {
namespace {

PlantState rk4(const PlantParams& p, const PlantState& s, double dt) {
  return plant_rk4_step(p, s, dt, [](const PlantState&, int, double& tl, double& tr) { tl = tr = 0.0; });
}

// Free wheels, no damping: the robot falls while rolling and yawing; nothing dissipates.
TEST(Plant, EnergyIsConservedWithoutTorque) {
  PlantParams p;
  PlantState s;
  s.theta_rad = 0.1;
  s.alpha_dot_l_rad_s = 2.0;  // rolling and yawing at once: every coupling term is exercised
  s.alpha_dot_r_rad_s = 5.0;
  const double e0 = plant_energy_j(p, s);
  for (int i = 0; i < 2000 && std::abs(s.theta_rad) < 1.2; ++i) s = rk4(p, s, 2e-4);
  EXPECT_GT(std::abs(s.theta_rad), 0.5) << "it should have fallen a good way";
  EXPECT_NEAR(plant_energy_j(p, s), e0, 1e-7 * std::abs(e0) + 1e-9);
}

// With the motors holding the wheels (alpha fixed), the whole robot rolls as one body:
// 1/2 (A + 2B cos + C) th'^2 + m g l cos th is conserved.
TEST(Plant, EnergyIsConservedWithTheWheelsLocked) {
  PlantParams p;
  const double m = p.body_mass_kg, l = p.com_height_m, r = p.wheel_radius_m;
  const double A = (m + 2 * p.wheel_mass_kg) * r * r + 2 * p.wheel_inertia_kg_m2, B = m * l * r,
               C = p.pitch_inertia_kg_m2 + m * l * l;
  auto energy = [&](double th, double w) {
    return 0.5 * (A + 2 * B * std::cos(th) + C) * w * w + m * 9.81 * l * std::cos(th);
  };
  double th = 0.05, w = 0.0;
  const double e0 = energy(th, w), dt = 1e-4;
  for (int i = 0; i < 5000; ++i) {
    auto acc = [&](double t, double v) {
      PlantState s;
      s.theta_rad = t;
      s.theta_dot_rad_s = v;
      return pitch_accel_for_wheel_accel(p, s, 0.0);
    };
    double k1t = w, k1w = acc(th, w);
    double k2t = w + dt / 2 * k1w, k2w = acc(th + dt / 2 * k1t, k2t);
    double k3t = w + dt / 2 * k2w, k3w = acc(th + dt / 2 * k2t, k3t);
    double k4t = w + dt * k3w, k4w = acc(th + dt * k3t, k4t);
    th += dt / 6 * (k1t + 2 * k2t + 2 * k3t + k4t);
    w += dt / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
  }
  EXPECT_GT(th, 0.3);
  EXPECT_NEAR(energy(th, w), e0, 1e-9 * e0);
}

// The torque-driven form and the wheel-acceleration form are the same physics; near
// upright, without yaw, both reduce to the cart-pole with wheel inertia:
//   (B + C) th'' = m g l th - (A + B) x'' / r.
TEST(Plant, TorqueFormMatchesWheelAccelerationFormAndTheLinearModel) {
  PlantParams p;
  const double m = p.body_mass_kg, l = p.com_height_m, r = p.wheel_radius_m;
  const double A = (m + 2 * p.wheel_mass_kg) * r * r + 2 * p.wheel_inertia_kg_m2, B = m * l * r,
               C = p.pitch_inertia_kg_m2 + m * l * l;
  for (double th : {-0.3, -0.01, 0.0, 0.002, 0.2}) {
    for (double tau : {-0.2, 0.0, 0.05, 0.3}) {
      PlantState s;
      s.theta_rad = th;
      s.theta_dot_rad_s = 0.4;
      PlantAccel a = plant_accel(p, s, tau / 2, tau / 2);
      EXPECT_NEAR(a.alpha_ddot_l_rad_s2, a.alpha_ddot_r_rad_s2, 1e-12);
      EXPECT_NEAR(pitch_accel_for_wheel_accel(p, s, a.alpha_ddot_l_rad_s2), a.theta_ddot_rad_s2, 1e-9);
      if (std::abs(th) < 0.01) {
        s.theta_dot_rad_s = 0.0;
        a = plant_accel(p, s, tau / 2, tau / 2);
        const double x_ddot = r * (a.alpha_ddot_l_rad_s2 + a.theta_ddot_rad_s2);
        EXPECT_NEAR((B + C) * a.theta_ddot_rad_s2, m * 9.81 * l * th - (A + B) * x_ddot / r,
                    1e-3 * std::abs(tau) + 1e-6);
      }
    }
  }
}

TEST(Plant, LeftRightSymmetry) {
  PlantParams p;
  PlantState s;
  s.theta_rad = 0.05;
  s.alpha_dot_l_rad_s = 3.0;
  s.alpha_dot_r_rad_s = 5.0;
  PlantState m = s;
  std::swap(m.alpha_dot_l_rad_s, m.alpha_dot_r_rad_s);
  PlantAccel a = plant_accel(p, s, 0.02, 0.1), b = plant_accel(p, m, 0.1, 0.02);
  EXPECT_NEAR(a.theta_ddot_rad_s2, b.theta_ddot_rad_s2, 1e-12);
  EXPECT_NEAR(a.alpha_ddot_l_rad_s2, b.alpha_ddot_r_rad_s2, 1e-12);
  EXPECT_NEAR(yaw_rate_rad_s(p, s), -yaw_rate_rad_s(p, m), 1e-12);
  // Equal torques, equal wheels: no yaw acceleration.
  PlantAccel e = plant_accel(p, PlantState{}, 0.1, 0.1);
  EXPECT_NEAR(e.alpha_ddot_l_rad_s2, e.alpha_ddot_r_rad_s2, 1e-12);
  // Upright is unstable: a forward lean falls forward.
  PlantState lean;
  lean.theta_rad = 0.01;
  EXPECT_GT(plant_accel(p, lean, 0, 0).theta_ddot_rad_s2, 0.0);
}

TEST(Stepper, PulloutTorqueQuantisationAndLostSteps) {
  StepperParams p;
  EXPECT_NEAR(stepper_pullout_torque_nm(p, 0.0), p.holding_torque_nm, 1e-12);
  EXPECT_NEAR(stepper_pullout_torque_nm(p, std::sqrt(3.0) * p.corner_speed_rad_s), p.holding_torque_nm / 2, 1e-12);
  const StepperAngleTable angles(p);
  StepperState s;
  s.enabled = true;
  s.rate_sps = 1500.0;
  stepper_advance(s, 0.0, 0.001);  // 1.5 microsteps due: one pulse issued
  EXPECT_EQ(s.steps, 1);
  const double step = 2 * 3.14159265358979 / 3200;
  EXPECT_NEAR(angles.commanded_rad(s), step, 1e-12);
  s.rate_sps = 0.0;
  // The rotor is pulled toward the commanded angle from either side.
  EXPECT_GT(stepper_torque_nm(p, angles, s, 0.0, 0.0), 0.0);
  EXPECT_LT(stepper_torque_nm(p, angles, s, 2 * step, 0.0), 0.0);
  // Past half an electrical cycle behind, the pull reverses: the rotor snaps a cycle back.
  const double cycle = 2 * 3.14159265358979 / p.rotor_teeth;
  EXPECT_LT(stepper_torque_nm(p, angles, s, step - 0.55 * cycle, 0.0), 0.0);
  EXPECT_GT(stepper_torque_nm(p, angles, s, step - 0.45 * cycle, 0.0), 0.0);
  const auto lost = [&](double alpha) {
    return stepper_full_steps_of_lag(stepper_electrical_lag_rad(p, angles, s, alpha));
  };
  EXPECT_EQ(lost(step - cycle), 4);
  EXPECT_EQ(lost(step), 0);
  s.enabled = false;
  EXPECT_NEAR(stepper_torque_nm(p, angles, s, 1.0, 0.0), 0.0, 1e-12);
}

// A rate the firmware commands for a moment inside a step takes over there: the phase is
// piecewise linear in time, the pulses over the step those of both pieces.
TEST(Stepper, ARateChangeInsideAStepTakesOverAtItsMoment) {
  StepperState s;
  s.rate_sps = 1000.0;
  stepper_command_rate(s, -3000.0, 10.0004, 10.0);
  EXPECT_TRUE(stepper_rate_change_pending(s));
  EXPECT_EQ(s.rate_sps, 1000.0) << "not yet";
  EXPECT_NEAR(stepper_phase_after_steps(s, 10.0, 0.0002), 0.2, 1e-9);
  EXPECT_NEAR(stepper_phase_after_steps(s, 10.0, 0.001), 1000.0 * 0.0004 - 3000.0 * 0.0006,
              1e-9);  // each rate over its part
  EXPECT_EQ(stepper_rate_after_sps(s, 10.0, 0.0003), 1000.0);
  EXPECT_EQ(stepper_rate_after_sps(s, 10.0, 0.0005), -3000.0);
  stepper_advance(s, 10.0, 0.001);
  EXPECT_FALSE(stepper_rate_change_pending(s));
  EXPECT_EQ(s.rate_sps, -3000.0);
  EXPECT_NEAR(s.phase_steps, -1.4, 1e-9);
  EXPECT_EQ(s.steps, -2) << "floor of the phase";
  // A command for a moment already past takes effect at once.
  stepper_command_rate(s, 500.0, 10.0, 10.001);
  EXPECT_EQ(s.rate_sps, 500.0);
  EXPECT_FALSE(stepper_rate_change_pending(s));
}

TEST(StripField, ClosedFormsAndTheirLimits) {
  StripParams p;
  const double a = 7.5, h = 5.0, t = 2.0;
  const double centre =
      p.remanence_t / (2 * 3.14159265358979) * (2 * std::atan(a / h) - 2 * std::atan(a / (h + t))) * 1e4;
  EXPECT_NEAR(strip_bz_gauss(p, 0.0, h), centre, 1e-9);
  EXPECT_NEAR(centre, 114.1, 0.5);  // about 114 G above a 0.22 T, 15 x 2 mm strip at 5 mm
  EXPECT_NEAR(strip_bz_gauss(p, 4.0, h), strip_bz_gauss(p, -4.0, h), 1e-12);
  EXPECT_LT(strip_bz_gauss(p, 4.0, h), centre);
  EXPECT_LT(strip_bz_gauss(p, 14.0, h), 0.0) << "the return flux reverses the field beyond the edge";
  // A semi-infinite strip far from its end is the infinite strip; at its end, half of it.
  for (double u : {0.0, 3.0, 9.0}) {
    EXPECT_NEAR(semi_infinite_strip_bz_gauss(p, 1e5, u, h), strip_bz_gauss(p, u, h), 1e-6);
    EXPECT_NEAR(semi_infinite_strip_bz_gauss(p, 0.0, u, h), strip_bz_gauss(p, u, h) / 2, 1e-9);
  }
  EXPECT_LT(semi_infinite_strip_bz_gauss(p, -30.0, 0.0, h), 0.05 * centre);
  // Closer is stronger (the pitch changes the gap).
  EXPECT_GT(strip_bz_gauss(p, 0.0, 3.0), strip_bz_gauss(p, 0.0, 5.0));
  // The closed form's four arctangents, over the sensors' whole range of offsets and gaps.
  for (double u = -60.0; u <= 60.0; u += 0.7) {
    for (double z : {0.05, 1.0, 5.0, 12.0, 40.0}) {
      const auto F = [&](double zz) { return std::atan((u + a) / zz) - std::atan((u - a) / zz); };
      EXPECT_NEAR(strip_bz_gauss(p, u, z), p.remanence_t / (2 * 3.14159265358979) * (F(z) - F(z + t)) * 1e4, 1e-9)
          << u << " " << z;
    }
  }
}

// A strip bent round a vertex: the distance to it, against the arc written out here (centre
// and tangent points from the turn), for turns either way and of any angle.
TEST(StripField, ABentCornerIsAnArcTangentToBothLegs) {
  const Vec2 v{100.0, 50.0};
  for (double turn_deg : {90.0, -90.0, 45.0, -135.0}) {
    const double heading = 0.3, turn = turn_deg * 3.14159265358979 / 180, r = 50.0;
    const Vec2 t_in{std::cos(heading), std::sin(heading)}, t_out{std::cos(heading + turn), std::sin(heading + turn)};
    const double tangent = r * std::tan(std::fabs(turn) / 2);
    const Vec2 left{-t_in.y_mm, t_in.x_mm};
    const Vec2 centre = v + (-tangent) * t_in + (turn > 0 ? r : -r) * left;
    // On the arc: distance 0; off it along the radius by d: distance |d|.
    for (double f : {0.0, 0.3, 0.5, 1.0}) {
      const double a = heading + (turn > 0 ? -1.0 : 1.0) * 3.14159265358979 / 2 + f * turn;
      const Vec2 radial{std::cos(a), std::sin(a)};
      for (double d : {0.0, 4.0, -6.0}) {
        EXPECT_NEAR(sim::distance_to_rounded_corner_mm(centre + (r + d) * radial, v, t_in, t_out, r), std::fabs(d),
                    1e-9)
            << turn_deg << " " << f << " " << d;
      }
    }
    // The vertex itself lies r (1 / cos(turn / 2) - 1) outside the arc.
    EXPECT_NEAR(sim::distance_to_rounded_corner_mm(v, v, t_in, t_out, r), r * (1 / std::cos(turn / 2) - 1), 1e-9);
    // Far up either leg, the lateral offset from that leg.
    EXPECT_NEAR(sim::distance_to_rounded_corner_mm(v + (-300.0) * t_in + 3.0 * left, v, t_in, t_out, r), 3.0, 1e-9);
    const Vec2 left_out{-t_out.y_mm, t_out.x_mm};
    EXPECT_NEAR(sim::distance_to_rounded_corner_mm(v + 300.0 * t_out + (-5.0) * left_out, v, t_in, t_out, r), 5.0,
                1e-9);
  }
}

// The ambient photocurrent adds to the tape's small reflection until the node crosses the
// comparator threshold: tape reads as floor. (Only far beyond that does the transistor saturate.)
TEST(IrModule, AmbientLightPushesTheTapeReadingAcrossTheThreshold) {
  IrSensorParams p;
  p.threshold_spread_v = 0.0;
  p.noise_v_rms = 0.0;
  auto reads_line = [&](double u, double lux) {
    IrModuleModel m;
    m.init(p, Rng(1));
    return m.update(u, 15.0, lux);
  };
  EXPECT_TRUE(reads_line(0.0, 500));     // tape
  EXPECT_FALSE(reads_line(30.0, 500));   // floor
  EXPECT_FALSE(reads_line(0.0, 12000));  // the spotlight: tape looks like floor
  // The crossover for tape lies just under 10 klux for these parameters.
  double lux = 500;
  while (reads_line(0.0, lux)) lux += 50;
  EXPECT_GT(lux, 8000);
  EXPECT_LT(lux, 11000);
  IrModuleModel m;
  m.init(p, Rng(1));
  m.update(0.0, 15.0, 1e6);
  EXPECT_NEAR(m.node_v(), p.vce_sat_v, 1e-9);
  EXPECT_NEAR(tape_coverage(0.0, 15.0, 2.0), 1.0, 2e-4);
  EXPECT_NEAR(tape_coverage(7.5, 15.0, 2.0), 0.5, 1e-6);
}

TEST(ImuModel, ReadsTiltAndAcceleration) {
  ImuParams p;
  p.gyro_bias_sigma_dps = 0;
  p.vibration_g_rms = 0;
  p.accel_noise_g_rthz = 0;
  p.gyro_noise_dps_rthz = 0;
  p.gyro_bias_walk_dps_rts = 0;
  ImuModel imu;
  imu.init(p, 9.81, Rng(3));
  for (int i = 0; i < 200; ++i) imu.update({0.1, 0, 0, 0, false, sincos_of(0.1)}, 0.001);
  fw::ImuRaw raw;
  ASSERT_TRUE(imu.read(raw));
  EXPECT_NEAR(raw.ax / 16384.0, -std::sin(0.1), 2e-4);
  EXPECT_NEAR(raw.az / 16384.0, std::cos(0.1), 2e-4);
  ImuModel acc;
  acc.init(p, 9.81, Rng(3));
  for (int i = 0; i < 200; ++i) acc.update({0, 0.5, 0, 0.981, false}, 0.001);
  ASSERT_TRUE(acc.read(raw));
  EXPECT_NEAR(raw.ax / 16384.0, 0.1, 2e-4);         // 0.1 g forward
  EXPECT_NEAR(raw.gy / 131.0, 0.5 * 57.2958, 0.1);  // 0.5 rad/s of pitch rate
  // The force a board at rest feels is the plant's gravity, read in units of 9.81 m/s^2.
  ImuModel moon;
  moon.init(p, 1.62, Rng(3));
  for (int i = 0; i < 200; ++i) moon.update({0, 0, 0, 0, false}, 0.001);
  ASSERT_TRUE(moon.read(raw));
  EXPECT_NEAR(raw.az / 16384.0, 1.62 / 9.81, 2e-4);
}

}  // namespace
}  // namespace magnav::sim

namespace magnav::sim {
namespace {

// Unequal wheels: turned alike, the robot still yaws, by mismatch * v / track width.
TEST(Plant, AWheelRadiusMismatchYawsARobotDrivenStraight) {
  PlantParams p;
  PlantState s;
  s.alpha_dot_l_rad_s = s.alpha_dot_r_rad_s = 3.0;  // rad/s, both wheels alike
  EXPECT_EQ(yaw_rate_rad_s(p, s), 0.0);
  p.wheel_radius_mismatch = 0.004;
  const double v = forward_speed_m_s(p, s);
  EXPECT_NEAR(yaw_rate_rad_s(p, s), 0.004 * v / p.track_width_m, 1e-15);
  EXPECT_GT(plant_derivative(p, s, 0, 0).psi_rad, 0.0) << "the bigger right wheel turns it left";
}

// Microsteps off their ideal by a pattern over each full step; whole full steps exact.
TEST(Stepper, MicrostepErrorIsAPatternOverEachFullStep) {
  StepperParams p;
  const double full = 2 * 3.14159265358979 / p.full_steps_per_rev;
  EXPECT_DOUBLE_EQ(stepper_angle_of_steps_rad(p, 4), 4 * stepper_rad_per_step(p));
  p.microstep_error_full_steps = 0.03;
  EXPECT_NEAR(stepper_angle_of_steps_rad(p, p.microsteps / 4.0), full / 4 + 0.03 * full, 1e-12);
  EXPECT_NEAR(stepper_angle_of_steps_rad(p, 5.0 * p.microsteps), 5 * full, 1e-12) << "whole full steps land exactly";
  StepperState s;
  s.steps = p.microsteps / 4;
  EXPECT_NEAR(StepperAngleTable(p).commanded_rad(s), full / 4 + 0.03 * full, 1e-12) << "the simulator's table agrees";
}

// The staircase's mean over a stretch of phase, in closed form, against the staircase
// summed finely: stretches within a level, across a few and across many full steps,
// negative phases, either order; ideal microsteps and 10 (not a power of two) too.
TEST(Stepper, TheStaircasesMeanOverAStretchIsItsAverage) {
  for (const auto& [microsteps, error] : {std::pair{16, 0.03}, std::pair{16, 0.0}, std::pair{10, 0.05}}) {
    StepperParams p;
    p.microsteps = microsteps;
    p.microstep_error_full_steps = error;
    const StepperAngleTable table(p);
    Rng rng(5);
    for (int i = 0; i < 90; ++i) {
      const double a = rng.uniform(-300.0, 300.0), b = a + rng.uniform(-1.0, 1.0) * (i % 3 == 0   ? 0.5
                                                                                     : i % 3 == 1 ? 5
                                                                                                  : 60);
      constexpr int kSamples = 20000;
      double sum = 0.0;
      for (int k = 0; k < kSamples; ++k) {
        const double phase = a + (b - a) * (k + 0.5) / kSamples;
        sum += stepper_angle_of_steps_rad(p, std::floor(phase));
      }
      // The midpoint sum is off by at most a level's share of 1 / kSamples per pulse crossed.
      const double crossed = std::floor(std::max(a, b)) - std::floor(std::min(a, b)) + 1;
      EXPECT_NEAR(table.mean_angle_rad(a, b), sum / kSamples, 2 * crossed * table.rad_per_step() / kSamples + 1e-12)
          << microsteps << " " << a << " " << b;
      EXPECT_EQ(table.mean_angle_rad(a, b), table.mean_angle_rad(b, a));
    }
    EXPECT_EQ(table.mean_angle_rad(7.25, 7.25), table.angle_rad(7));
    EXPECT_EQ(table.mean_angle_rad(-0.75, -0.25), table.angle_rad(-1));
  }
}

// The Hall channel as the ADC converts it: the counts average the transfer of the sensor's
// output (INL bow, the knee's compression above 2.45 V) and spread by the sensor's noise
// through that transfer's slope plus the converter's own, mid-range and above the knee.
TEST(HallArrayModel, ConversionsAverageTheTransferAndSpreadByBothNoises) {
  HallSensorParams p;
  p.adc_gain_error_sigma = 0.0;  // counts per volt exactly nominal
  HallArrayModel hall;
  hall.init(p, 2, Rng(9));
  const double fields[2] = {0.0, 1000.0};  // null; ~0.9 V above it, past the knee
  hall.set_fields(fields);
  const double counts_per_v = 4095.0 / p.adc_full_scale_v;
  for (int i = 0; i < 2; ++i) {
    const double v_in = hall.output_v(i), x = v_in / p.adc_full_scale_v;
    double v = v_in + p.adc_inl_v * 4.0 * x * (1.0 - x),
           slope = 1.0 + p.adc_inl_v * 4.0 * (1.0 - 2.0 * x) / p.adc_full_scale_v;
    if (v > p.adc_knee_v) v = p.adc_knee_v + 0.35 * (v - p.adc_knee_v), slope *= 0.35;
    const double sigma = std::hypot(p.noise_v_rms * slope * counts_per_v, p.adc_noise_counts);
    EXPECT_EQ(i == 1, v_in > p.adc_knee_v) << "channel " << i << " at " << v_in << " V";
    constexpr int kN = 40000;
    double sum = 0.0, sum_sq = 0.0;
    for (int k = 0; k < kN; ++k) {
      uint16_t c[2];
      hall.convert(c);
      sum += c[i], sum_sq += static_cast<double>(c[i]) * c[i];
    }
    const double mean = sum / kN, sd = std::sqrt(sum_sq / kN - mean * mean);
    EXPECT_NEAR(mean, v * counts_per_v, 4 * sigma / std::sqrt(kN)) << "channel " << i;
    EXPECT_NEAR(sd, std::sqrt(sigma * sigma + 1.0 / 12), 0.03 * sigma) << "channel " << i;  // rounding adds 1/12
  }
}

// The floor's slip: stationary at its rms, correlated over its length, the same process
// however finely the distance is cut.
TEST(FloorRoughness, AGaussMarkovProcessOverTheDistanceRolled) {
  FloorParams p;
  EXPECT_EQ(FloorRoughness(p, Rng(1)).radius_mismatch(), 0.0) << "off by default";
  p.roughness_slip_rms = 0.004;
  p.roughness_length_mm = 20;
  const auto stats = [&](double step_mm, double lag_mm) {
    FloorRoughness f(p, Rng(5));
    const int n = static_cast<int>(400000 / step_mm), lag = static_cast<int>(lag_mm / step_mm);
    std::vector<double> m(n);
    for (int i = 0; i < n; ++i) {
      f.roll(step_mm, -step_mm);  // either direction of rolling counts
      m[i] = f.radius_mismatch();
    }
    double var = 0, cov = 0;
    for (int i = 0; i + lag < n; ++i) var += m[i] * m[i], cov += m[i] * m[i + lag];
    return std::pair{var / (n - lag), cov / var};
  };
  // The difference of two independent wheels: variance 2 sigma^2; correlation e^-1 at L.
  for (double step : {0.25, 2.0}) {
    const auto [var, rho] = stats(step, 20.0);
    EXPECT_NEAR(var, 2 * 0.004 * 0.004, 0.08 * 2 * 0.004 * 0.004) << step;
    EXPECT_NEAR(rho, std::exp(-1.0), 0.04) << step;
  }
}

// A board mounted tilted reads the body's tilt plus its own; cross-axis sensitivity mixes
// a fraction of each axis into the other.
TEST(ImuModel, MountingTiltAndCrossAxisSensitivity) {
  ImuParams p;
  p.gyro_bias_sigma_dps = p.vibration_g_rms = p.accel_noise_g_rthz = p.gyro_noise_dps_rthz = p.gyro_bias_walk_dps_rts =
      0;
  const auto accel_at_rest = [&](double theta) {
    ImuModel imu;
    imu.init(p, 9.81, Rng(3));
    for (int i = 0; i < 200; ++i) imu.update({theta, 0, 0, 0, false, sincos_of(theta)}, 0.001);
    fw::ImuRaw raw;
    imu.read(raw);
    return std::pair{raw.ax / 16384.0, raw.az / 16384.0};
  };
  p.mount_pitch_deg = 2.0;
  const auto [ax, az] = accel_at_rest(0.0);
  EXPECT_NEAR(std::atan2(-ax, az) * 57.29578, 2.0, 0.01) << "upright reads as the mounting tilt";
  const auto [bx, bz] = accel_at_rest(-2.0 / 57.29578);
  EXPECT_NEAR(bx, 0.0, 1e-4) << "tilted back by it, the board is level";
  p.mount_pitch_deg = 0.0;
  p.accel_cross_axis = 0.02;
  const auto [cx, cz] = accel_at_rest(0.0);
  EXPECT_NEAR(cx, 0.02, 1e-4);
  EXPECT_NEAR(cz, 1.0, 1e-4);
}

}  // namespace
}  // namespace magnav::sim

namespace magnav::sim {
namespace {

// Rotation gives sin and cos of a + d to rounding in every branch (no term, three terms,
// the short and the long series, libm), so carrying angles by it changes no physics.
TEST(SinCosRotated, AgreesWithLibmInEveryBranch) {
  double worst = 0.0;
  for (double a : {0.0, 0.3, -1.2, 2.9, 100.7}) {
    for (double d : {0.0, 1e-9, -3e-4, 0.0078, -0.0079, 0.1, 0.25, -0.2501, 0.5, -0.99, 1.0, 1.7, -3.0}) {
      const SinCos r = sincos_rotated(sincos_of(a), d);
      // The reference in long double: a + d itself would round at a = 100.7.
      const long double x = static_cast<long double>(a) + static_cast<long double>(d);
      worst = std::max({worst, static_cast<double>(std::fabs(r.s - std::sin(x))),
                        static_cast<double>(std::fabs(r.c - std::cos(x)))});
    }
  }
  EXPECT_LT(worst, 2e-15);
}

}  // namespace
}  // namespace magnav::sim
