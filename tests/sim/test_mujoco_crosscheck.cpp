// An independent engine: the TWIP of sim/plant built in MuJoCo from the same PlantParams
// (masses, inertias, wheel geometry) and compared three ways.
//
// 1. Accelerations at 1,000 random states and wheel torques. Rolling is a set of joint
//    couplings on the circle the robot drives at that instant: a hub hinge at the
//    circle's centre, a radial slide held at zero (no side slip), a heading hinge, the
//    pitch hinge and the wheels, tied by two fixed tendons (forward speed R psi' =
//    r (wheel spin + pitch rate); yaw rate = r (spin_R - spin_L) / d) held at their
//    lengths. In these coordinates both rolling constraints are linear with constant
//    coefficients, so MuJoCo's constraint acceleration (which leaves out dJ/dt qdot) is
//    exact: side-slip, centripetal and Chaplygin terms all come out of its equations of
//    motion. MuJoCo's constraints are soft by (1 - d) / d of their acceleration (d at most
//    0.9999); the accelerations at d = 0.9999 and 0.9998 extrapolated to d = 1
//    (Richardson, error O(((1 - d) / d)^2) ~ 1e-8) agree with the plant to 3e-7 of their
//    size: the tolerance is 1e-5. A plant without the Chaplygin term misses by 0.2.
// 2. Short open-loop trajectories at constant torques, with rolling as contact (sphere
//    wheels on a plane, friction far from its cone, near-rigid impedance; MuJoCo's
//    velocity stabilisation keeps the side slip at ~1e-5 m/s), both engines RK4 at 0.1 ms.
//    The upright is unstable (rate lambda, computed from the plant): the horizon is 3 /
//    lambda, over which a difference grows ~20-fold: the contacts' 1e-4 softness becomes
//    ~2e-3 of the way driven (5e-3 allowed) and pitch and heading agree within 1e-3 rad;
//    past ~10 / lambda any two engines part.
// 3. A closed loop: the firmware balancing the robot on each engine through the stepper
//    model, 4 s from a 1-degree release. The loop is stable, so differences do not grow:
//    pitch within 0.05 degree, distance within 1 mm.
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "core/format.hpp"
#include "firmware/params.hpp"
#include "firmware/tasks.hpp"
#include "sim/plant.hpp"
#include "sim/rng.hpp"
#include "sim/stepper.hpp"
#include "tests/support/fake_hal.hpp"
#include "tests/support/test_support.hpp"

namespace magnav::sim {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

// A model from MJCF text; null with the error when it does not load.
struct MjModelData {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  MjModelData(const std::string& xml, const test::TempDir& dir) {
    const std::string path = dir.write("model.xml", xml);
    char err[1000] = "";
    m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
    if (!m) throw std::runtime_error(std::string("MuJoCo: ") + err);
    d = mj_makeData(m);
  }
  ~MjModelData() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  MjModelData(const MjModelData&) = delete;
  MjModelData& operator=(const MjModelData&) = delete;
};

std::string body_and_wheels_mjcf(const PlantParams& p, bool sphere_wheels) {
  const double J = p.wheel_inertia_kg_m2;
  std::string x = format(
      "<joint name=\"pitch\" type=\"hinge\" axis=\"0 1 0\"/>\n"
      "<inertial pos=\"0 0 %.17g\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>\n",
      p.com_height_m, p.body_mass_kg, p.roll_inertia_kg_m2, p.pitch_inertia_kg_m2, p.yaw_inertia_kg_m2);
  for (const auto& [name, y] : {std::pair{"l", p.track_width_m / 2}, std::pair{"r", -p.track_width_m / 2}}) {
    x += format("<body name=\"wheel_%s\" pos=\"0 %.17g 0\"><joint name=\"alpha_%s\" type=\"hinge\" axis=\"0 1 0\"/>\n",
                name, y, name);
    x += format("<inertial pos=\"0 0 0\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>\n", p.wheel_mass_kg, J / 2,
                J, J / 2);
    if (sphere_wheels) x += format("<geom type=\"sphere\" size=\"%.17g\" mass=\"0\"/>\n", p.wheel_radius_m);
    x += "</body>\n";
  }
  return x;
}

const char* kActuators = "<actuator><motor joint=\"alpha_l\"/><motor joint=\"alpha_r\"/></actuator>\n";
const char* kMassless = "<inertial pos=\"0 0 0\" mass=\"1e-9\" diaginertia=\"1e-12 1e-12 1e-12\"/>\n";

// 1. The robot on the circle of radius R = v / psi' it drives at this instant; qpos/qvel:
// orbit, radial, heading, pitch, alpha_l, alpha_r. `d` is the constraints' impedance.
std::string instant_circle_mjcf(const PlantParams& p, const PlantState& s, double d) {
  const double r = p.wheel_radius_m, R = forward_speed_m_s(p, s) / yaw_rate_rad_s(p, s);
  const double cx = s.x_m - R * std::sin(s.psi_rad), cy = s.y_m + R * std::cos(s.psi_rad);
  const std::string soft = format("solimp=\"%.6f %.6f 0.001\" solref=\"-1 -1000\"", d, d);
  std::string x = "<mujoco>\n";
  x += format("<option timestep=\"1e-4\" gravity=\"0 0 %.17g\" iterations=\"200\" tolerance=\"1e-15\"/>\n<worldbody>\n",
              -p.gravity_m_s2);
  x += format("<body name=\"hub\" pos=\"%.17g %.17g %.17g\" euler=\"0 0 %.17g\">\n", cx, cy, r, s.psi_rad * kRadToDeg);
  x += std::string("<joint name=\"orbit\" type=\"hinge\" axis=\"0 0 1\"/>\n") + kMassless;
  x += format("<body name=\"slider\" pos=\"0 %.17g 0\">\n", -R);
  x += std::string("<joint name=\"radial\" type=\"slide\" axis=\"0 1 0\"/>\n") + kMassless;
  x += std::string("<body name=\"axle\"><joint name=\"heading\" type=\"hinge\" axis=\"0 0 1\"/>\n") + kMassless;
  x += "<body name=\"base\">\n" + body_and_wheels_mjcf(p, false) + "</body></body></body></body>\n</worldbody>\n";
  x += format(
      "<tendon>\n<fixed name=\"forward\"><joint joint=\"orbit\" coef=\"%.17g\"/><joint joint=\"pitch\" coef=\"%.17g\"/>"
      "<joint joint=\"alpha_l\" coef=\"%.17g\"/><joint joint=\"alpha_r\" coef=\"%.17g\"/></fixed>\n",
      R, -r, -r / 2, -r / 2);
  x += format(
      "<fixed name=\"yaw\"><joint joint=\"orbit\" coef=\"1\"/><joint joint=\"heading\" coef=\"1\"/>"
      "<joint joint=\"alpha_l\" coef=\"%.17g\"/><joint joint=\"alpha_r\" coef=\"%.17g\"/></fixed>\n</tendon>\n",
      r / p.track_width_m, -r / p.track_width_m);
  x += "<equality>\n" + format("<joint joint1=\"radial\" polycoef=\"0 0 0 0 0\" %s/>\n", soft.c_str());
  x += format("<tendon tendon1=\"forward\" polycoef=\"%.17g 0 0 0 0\" %s/>\n", -r * s.theta_rad, soft.c_str());
  x += format("<tendon tendon1=\"yaw\" polycoef=\"0 0 0 0 0\" %s/>\n</equality>\n", soft.c_str());
  return x + kActuators + "</mujoco>\n";
}

PlantAccel mujoco_accel_at(const PlantParams& p, const PlantState& s, double tl, double tr, double d,
                           const test::TempDir& dir) {
  MjModelData mj(instant_circle_mjcf(p, s, d), dir);
  mj.d->qpos[3] = s.theta_rad;
  mj.d->qvel[0] = yaw_rate_rad_s(p, s);
  mj.d->qvel[3] = s.theta_dot_rad_s, mj.d->qvel[4] = s.alpha_dot_l_rad_s, mj.d->qvel[5] = s.alpha_dot_r_rad_s;
  mj.d->ctrl[0] = tl, mj.d->ctrl[1] = tr;
  mj_forward(mj.m, mj.d);
  return {mj.d->qacc[3], mj.d->qacc[4], mj.d->qacc[5]};
}

TEST(MujocoCrossCheck, AccelerationsAgreeAtRandomStatesAndTorques) {
  const PlantParams p;
  test::TempDir dir;
  Rng rng(2026);
  double worst = 0;
  for (int i = 0; i < 1000; ++i) {
    // Driving forward or back while turning either way (the instant circle needs v and
    // psi' both non-zero), tilted, with any torques the steppers can give.
    PlantState s;
    s.x_m = rng.uniform(-1, 1), s.y_m = rng.uniform(-1, 1), s.psi_rad = rng.uniform(-3, 3);
    s.theta_rad = rng.uniform(-0.35, 0.35), s.theta_dot_rad_s = rng.uniform(-2, 2);
    const double spin = rng.uniform(0.5, 6) * (rng.uniform() < 0.5 ? -1 : 1);
    const double turn = rng.uniform(0.2, 3) * (rng.uniform() < 0.5 ? -1 : 1);
    s.alpha_dot_l_rad_s = spin - turn - s.theta_dot_rad_s, s.alpha_dot_r_rad_s = spin + turn - s.theta_dot_rad_s;
    const double tl = rng.uniform(-0.3, 0.3), tr = rng.uniform(-0.3, 0.3);
    const PlantAccel a1 = mujoco_accel_at(p, s, tl, tr, 0.9999, dir), a2 = mujoco_accel_at(p, s, tl, tr, 0.9998, dir);
    const PlantAccel want = plant_accel(p, s, tl, tr);
    const double got[3] = {2 * a1.theta_ddot_rad_s2 - a2.theta_ddot_rad_s2,
                           2 * a1.alpha_ddot_l_rad_s2 - a2.alpha_ddot_l_rad_s2,
                           2 * a1.alpha_ddot_r_rad_s2 - a2.alpha_ddot_r_rad_s2};
    const double ref[3] = {want.theta_ddot_rad_s2, want.alpha_ddot_l_rad_s2, want.alpha_ddot_r_rad_s2};
    for (int k = 0; k < 3; ++k) {
      const double err = std::fabs(got[k] - ref[k]) / (1.0 + std::fabs(ref[k]));
      worst = std::max(worst, err);
      ASSERT_LT(err, 1e-5) << "state " << i << " component " << k << ": MuJoCo " << got[k] << ", plant " << ref[k];
    }
  }
  std::printf("accelerations: worst relative difference %.2g over 1000 states\n", worst);
}

// 2 and 3: rolling as contact. qpos/qvel: x, y, z, yaw, pitch, alpha_l, alpha_r.
enum Dof { kX, kY, kZ, kYaw, kPitch, kAlphaL, kAlphaR };
constexpr double kPenetration_m = 1e-9;  // a contact counts below zero distance

std::string contact_mjcf(const PlantParams& p, double dt) {
  std::string x = "<mujoco>\n";
  x += format(
      "<option timestep=\"%.17g\" integrator=\"RK4\" gravity=\"0 0 %.17g\" cone=\"elliptic\" iterations=\"100\" "
      "tolerance=\"1e-14\"/>\n",
      dt, -p.gravity_m_s2);
  // Direct solref (-stiffness, -damping): no spring to speak of at the touching depth, a
  // stiff damper that removes any slip velocity within a millisecond.
  x += "<default><geom solimp=\"0.9999 0.9999 0.001\" solref=\"-1 -1000\" friction=\"20 0 0\" "
       "condim=\"3\"/></default>\n";
  x += "<worldbody>\n<geom name=\"floor\" type=\"plane\" size=\"50 50 1\"/>\n";
  x += format("<body name=\"base\" pos=\"0 0 %.17g\">\n", p.wheel_radius_m);
  x += "<joint name=\"x\" type=\"slide\" axis=\"1 0 0\"/><joint name=\"y\" type=\"slide\" axis=\"0 1 0\"/>\n";
  x += "<joint name=\"z\" type=\"slide\" axis=\"0 0 1\"/><joint name=\"yaw\" type=\"hinge\" axis=\"0 0 1\"/>\n";
  x += body_and_wheels_mjcf(p, true) + "</body>\n</worldbody>\n";
  return x + kActuators + "</mujoco>\n";
}

class ContactTwip {
 public:
  ContactTwip(const PlantParams& p, double dt) : p_(p), mj_(contact_mjcf(p, dt), dir_) {}
  void set_state(const PlantState& s) {
    mj_resetData(mj_.m, mj_.d);
    double* q = mj_.d->qpos;
    double* v = mj_.d->qvel;
    q[kX] = s.x_m, q[kY] = s.y_m, q[kZ] = -kPenetration_m, q[kYaw] = s.psi_rad, q[kPitch] = s.theta_rad;
    q[kAlphaL] = s.alpha_l_rad, q[kAlphaR] = s.alpha_r_rad;
    const double speed = forward_speed_m_s(p_, s);
    v[kX] = speed * std::cos(s.psi_rad), v[kY] = speed * std::sin(s.psi_rad), v[kYaw] = yaw_rate_rad_s(p_, s);
    v[kPitch] = s.theta_dot_rad_s, v[kAlphaL] = s.alpha_dot_l_rad_s, v[kAlphaR] = s.alpha_dot_r_rad_s;
  }
  PlantState state() const {
    const double* q = mj_.d->qpos;
    const double* v = mj_.d->qvel;
    PlantState s;
    s.x_m = q[kX], s.y_m = q[kY], s.psi_rad = q[kYaw], s.theta_rad = q[kPitch], s.alpha_l_rad = q[kAlphaL],
    s.alpha_r_rad = q[kAlphaR];
    s.theta_dot_rad_s = v[kPitch], s.alpha_dot_l_rad_s = v[kAlphaL], s.alpha_dot_r_rad_s = v[kAlphaR];
    return s;
  }
  void step(double tl, double tr) {
    mj_.d->ctrl[0] = tl, mj_.d->ctrl[1] = tr;
    mj_step(mj_.m, mj_.d);
  }
  int contacts() const { return mj_.d->ncon; }

 private:
  PlantParams p_;
  test::TempDir dir_;
  MjModelData mj_;
};

// The plant's RK4 with the torques held over the step, as MuJoCo holds its controls.
PlantState plant_step(const PlantParams& p, const PlantState& s, double dt, double tl, double tr) {
  return plant_rk4_step(p, s, dt, [&](const PlantState&, int, double& l, double& r) { l = tl, r = tr; });
}

// The upright's unstable rate with the wheels free: sqrt(d theta'' / d theta) at rest.
double unstable_rate_per_s(const PlantParams& p) {
  PlantState up, tilted;
  tilted.theta_rad = 1e-6;
  return std::sqrt((plant_accel(p, tilted, 0, 0).theta_ddot_rad_s2 - plant_accel(p, up, 0, 0).theta_ddot_rad_s2) /
                   1e-6);
}

TEST(MujocoCrossCheck, ShortOpenLoopTrajectoriesAgree) {
  const PlantParams p;
  const double dt = 1e-4, lambda = unstable_rate_per_s(p), horizon_s = 3.0 / lambda;
  EXPECT_GT(lambda, 5.0);
  EXPECT_LT(lambda, 40.0);
  ContactTwip mj(p, dt);
  Rng rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    PlantState s;
    s.psi_rad = rng.uniform(-3, 3), s.theta_rad = rng.uniform(-0.05, 0.05), s.theta_dot_rad_s = rng.uniform(-0.3, 0.3);
    s.alpha_dot_l_rad_s = rng.uniform(-3, 3), s.alpha_dot_r_rad_s = s.alpha_dot_l_rad_s + rng.uniform(-2, 2);
    const double tl = rng.uniform(-0.05, 0.05), tr = rng.uniform(-0.05, 0.05);
    mj.set_state(s);
    PlantState x = s;
    const int n = static_cast<int>(horizon_s / dt);
    for (int k = 0; k < n; ++k) {
      mj.step(tl, tr);
      x = plant_step(p, x, dt, tl, tr);
    }
    ASSERT_EQ(mj.contacts(), 2) << "both wheels stay on the floor";
    const PlantState m = mj.state();
    EXPECT_NEAR(m.theta_rad, x.theta_rad, 1e-3) << "trial " << trial;
    EXPECT_NEAR(m.psi_rad, x.psi_rad, 1e-3) << "trial " << trial;
    // Positions to the contacts' softness times the growth: 1e-4 x e^3 ~ 2e-3 of the way
    // driven (5e-3 allowed).
    const double driven = std::hypot(x.x_m - s.x_m, x.y_m - s.y_m);
    EXPECT_LT(std::hypot(m.x_m - x.x_m, m.y_m - x.y_m), 5e-3 * driven + 1e-6)
        << "trial " << trial << ", drove " << driven << " m";
    EXPECT_NEAR(m.alpha_dot_l_rad_s, x.alpha_dot_l_rad_s, 1e-2 * (1 + std::fabs(x.alpha_dot_l_rad_s)))
        << "trial " << trial;
  }
  std::printf("open loop: horizon %.3f s (3 / lambda, lambda = %.1f /s)\n", horizon_s, lambda);
}

// The firmware balancing on an engine: a perfect tilt sensor (the same for both), the
// A4988/NEMA 17 model between the step rates and the wheels.
template <class Engine>
std::vector<PlantState> balance_with_firmware(Engine& engine, double seconds) {
  fw::FirmwareParams params;
  test::FakeHal hal;
  hal.keep_records = false;
  fw::RobotFirmware firmware;
  char why[160];
  if (!firmware.init(params, hal, why, sizeof why)) throw std::runtime_error(why);
  // A line centred under the array, so that the navigation asks for no turn.
  for (int i = 0; i < 5; ++i) hal.adc[i] = static_cast<uint16_t>(1.65 / 3.3 * 4095);
  hal.adc[2] = static_cast<uint16_t>(1.95 / 3.3 * 4095);
  int tick = 0;
  const auto run_tick = [&] {
    if (tick % 4 == 0) firmware.navigation_tick();
    firmware.balance_tick();
    hal.t_us += 5000;
    ++tick;
  };
  // Held upright until armed.
  hal.set_pitch(0.0);
  while (firmware.balance().safety_state() != fw::SafetyState::armed && tick < 2000) run_tick();
  if (firmware.balance().safety_state() != fw::SafetyState::armed) throw std::runtime_error("never armed");
  const StepperParams sp;
  const StepperAngleTable angles(sp);
  StepperState st[2];
  st[0].enabled = st[1].enabled = true;
  PlantState x;
  x.theta_rad = 1.0 / kRadToDeg;
  engine.set_state(x);
  std::vector<PlantState> trace;
  const double dt = 1e-4;
  for (int k = 0; k < static_cast<int>(seconds * 200); ++k) {
    x = engine.state();
    hal.set_pitch(x.theta_rad * kRadToDeg, x.theta_dot_rad_s * kRadToDeg);
    run_tick();
    st[0].rate_sps = hal.step_rate[fw::kLeft], st[1].rate_sps = hal.step_rate[fw::kRight];
    for (int j = 0; j < 50; ++j) {
      const PlantState now = engine.state();
      const double tl = stepper_torque_nm(sp, angles, st[0], now.alpha_l_rad, now.alpha_dot_l_rad_s);
      const double tr = stepper_torque_nm(sp, angles, st[1], now.alpha_r_rad, now.alpha_dot_r_rad_s);
      engine.step(tl, tr);
      const double t = (k * 50 + j) * dt;
      stepper_advance(st[0], t, dt);
      stepper_advance(st[1], t, dt);
    }
    trace.push_back(engine.state());
  }
  return trace;
}

// The plant as an engine with the same interface.
class PlantEngine {
 public:
  explicit PlantEngine(const PlantParams& p) : p_(p) {}
  void set_state(const PlantState& s) { x_ = s; }
  PlantState state() const { return x_; }
  void step(double tl, double tr) { x_ = plant_step(p_, x_, 1e-4, tl, tr); }

 private:
  PlantParams p_;
  PlantState x_;
};

TEST(MujocoCrossCheck, TheFirmwareBalancesBothEnginesAlike) {
  const PlantParams p;
  ContactTwip mj(p, 1e-4);
  PlantEngine plant(p);
  const auto a = balance_with_firmware(mj, 4.0), b = balance_with_firmware(plant, 4.0);
  ASSERT_EQ(a.size(), b.size());
  double worst_pitch_deg = 0, pitch_sq = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double dp = (a[i].theta_rad - b[i].theta_rad) * kRadToDeg;
    worst_pitch_deg = std::max(worst_pitch_deg, std::fabs(dp));
    pitch_sq += b[i].theta_rad * b[i].theta_rad;
  }
  // It balanced and drove: upright within a few degrees, forward some way.
  EXPECT_LT(std::sqrt(pitch_sq / static_cast<double>(b.size())) * kRadToDeg, 3.0);
  EXPECT_GT(b.back().x_m, 0.05);
  EXPECT_LT(worst_pitch_deg, 0.05);
  EXPECT_NEAR(a.back().x_m, b.back().x_m, 1e-3);
  EXPECT_NEAR(a.back().y_m, b.back().y_m, 1e-3);
  std::printf("closed loop: worst pitch difference %.3g deg, distance %.4f vs %.4f m\n", worst_pitch_deg, a.back().x_m,
              b.back().x_m);
}

}  // namespace
}  // namespace magnav::sim
