// Kane's equations, one per independent speed, evaluated from first principles at the
// plant's accelerations: each body's mass centre and angular velocity are written out from
// the configuration (nothing of plant.cpp's coefficients is used), their accelerations
// taken by finite differences along the motion, the partial velocities by differences in
// the speeds. A missing or wrong term leaves a residual in the equation it belongs to,
// even one that does no work (a workless pair such as the Chaplygin coupling and its
// centrifugal twin leaves the energy test blind).
//
// Coordinates: axle x, y; heading psi; pitch theta; the wheels' absolute spins phi_l,
// phi_r (phi = alpha + theta). Independent speeds u = (theta', phi_l', phi_r'); rolling
// without slip: v = r (phi_l' + phi_r') / 2 along the heading, psi' = r (phi_r' - phi_l') / d.
#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "sim/plant.hpp"
#include "sim/rng.hpp"

namespace magnav::sim {
namespace {

using V3 = std::array<double, 3>;

V3 operator+(const V3& a, const V3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V3 operator-(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 operator*(double k, const V3& a) { return {k * a[0], k * a[1], k * a[2]}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

struct Config {
  double x, y, psi, theta, phi_l, phi_r;
};
struct Speeds {
  double theta, phi_l, phi_r;
};

Config operator+(const Config& a, const Config& b) {
  return {a.x + b.x, a.y + b.y, a.psi + b.psi, a.theta + b.theta, a.phi_l + b.phi_l, a.phi_r + b.phi_r};
}
Config operator*(double k, const Config& a) {
  return {k * a.x, k * a.y, k * a.psi, k * a.theta, k * a.phi_l, k * a.phi_r};
}
Speeds operator+(const Speeds& a, const Speeds& b) { return {a.theta + b.theta, a.phi_l + b.phi_l, a.phi_r + b.phi_r}; }
Speeds operator*(double k, const Speeds& a) { return {k * a.theta, k * a.phi_l, k * a.phi_r}; }

const V3 kUp{0, 0, 1};
V3 forward_of(double psi) { return {std::cos(psi), std::sin(psi), 0}; }
V3 left_of(double psi) { return {-std::sin(psi), std::cos(psi), 0}; }

// The three bodies (0: the body, 1: left wheel, 2: right wheel): mass centre, angular velocity.
struct Bodies {
  std::array<V3, 3> com, omega;
};

Bodies bodies_at(const PlantParams& p, const Config& q, const Speeds& u) {
  const double r = p.wheel_radius_m, l = p.com_height_m, half = p.track_width_m / 2;
  const V3 h = forward_of(q.psi), n = left_of(q.psi);
  const V3 axle{q.x, q.y, r};
  const double psi_dot = r * (u.phi_r - u.phi_l) / p.track_width_m;
  // The body pitches about the left axis n; a wheel spins about it; all yaw with the heading.
  return {{axle + (l * std::sin(q.theta)) * h + (l * std::cos(q.theta)) * kUp, axle + half * n, axle - half * n},
          {psi_dot * kUp + u.theta * n, psi_dot * kUp + u.phi_l * n, psi_dot * kUp + u.phi_r * n}};
}

// The inertia about a mass centre applied to w, in the world frame: the body's principal
// axes are its roll axis (I1), the left axis (pitch, I2) and its yaw axis (I3), tilted by
// theta; a wheel has J about the axle and J / 2 about any diameter.
V3 inertia_times(const PlantParams& p, int body, const Config& q, const V3& w) {
  const V3 n = left_of(q.psi);
  if (body > 0) {
    const double J = p.wheel_inertia_kg_m2, along = dot(w, n);
    return (J * along) * n + (J / 2) * (w - along * n);
  }
  const V3 h = forward_of(q.psi);
  const V3 roll_axis = std::cos(q.theta) * h - std::sin(q.theta) * kUp,
           yaw_axis = std::sin(q.theta) * h + std::cos(q.theta) * kUp;
  return (p.roll_inertia_kg_m2 * dot(w, roll_axis)) * roll_axis + (p.pitch_inertia_kg_m2 * dot(w, n)) * n +
         (p.yaw_inertia_kg_m2 * dot(w, yaw_axis)) * yaw_axis;
}

// q' from the speeds: the rolling constraints.
Config config_rate(const PlantParams& p, const Config& q, const Speeds& u) {
  const double r = p.wheel_radius_m, v = r * (u.phi_l + u.phi_r) / 2;
  return {
      v * std::cos(q.psi), v * std::sin(q.psi), r * (u.phi_r - u.phi_l) / p.track_width_m, u.theta, u.phi_l, u.phi_r};
}

// Kane's equation for each speed, F_r + F*_r (N m), at the state with the accelerations
// `du` of the speeds and the motor torques (on each wheel about the axle, the reaction on
// the body). Rolling contact forces act where the wheel does not move: they drop out.
std::array<double, 3> kane_residuals_nm(const PlantParams& p, const PlantState& s, const Speeds& du, double tau_l,
                                        double tau_r) {
  const Config q{s.x_m, s.y_m, s.psi_rad, s.theta_rad, s.alpha_l_rad + s.theta_rad, s.alpha_r_rad + s.theta_rad};
  const Speeds u{s.theta_dot_rad_s, s.alpha_dot_l_rad_s + s.theta_dot_rad_s, s.alpha_dot_r_rad_s + s.theta_dot_rad_s};
  // Steps: h for the stencils over positions (fourth order: truncation ~h^4, round-off
  // ~1e-16 / h^2), hq for q'' (second order, on speeds of order 1).
  constexpr double h = 2e-4, hq = 1e-6;
  // The motion to second order in t: q(t) = q + q' t + q'' t^2 / 2, q'' by a central
  // difference of the constraints' q' along it; u(t) = u + u' t.
  const Config rate = config_rate(p, q, u);
  const Config accel =
      (0.5 / hq) * (config_rate(p, q + hq * rate, u + hq * du) + -1.0 * config_rate(p, q + -hq * rate, u + -hq * du));
  const auto bodies_at_t = [&](double t) { return bodies_at(p, q + t * rate + (t * t / 2) * accel, u + t * du); };
  const Bodies b0 = bodies_at_t(0), bp = bodies_at_t(h), bm = bodies_at_t(-h), bpp = bodies_at_t(2 * h),
               bmm = bodies_at_t(-2 * h);
  const double mass[3] = {p.body_mass_kg, p.wheel_mass_kg, p.wheel_mass_kg};
  const V3 n = left_of(q.psi), gravity{0, 0, -p.gravity_m_s2};
  const V3 applied_torque[3] = {(-(tau_l + tau_r)) * n, tau_l * n, tau_r * n};
  std::array<double, 3> residual{0, 0, 0};
  for (int r = 0; r < 3; ++r) {
    // Partial velocities: what a unit of speed r gives each body (velocities are linear in u).
    const Speeds unit{r == 0 ? 1.0 : 0.0, r == 1 ? 1.0 : 0.0, r == 2 ? 1.0 : 0.0};
    const Config dq = config_rate(p, q, unit);
    const Bodies ahead = bodies_at(p, q + h * dq, unit), behind = bodies_at(p, q + -h * dq, unit),
                 here = bodies_at(p, q, unit);
    for (int k = 0; k < 3; ++k) {
      const V3 partial_v = (0.5 / h) * (ahead.com[k] - behind.com[k]);
      // Fourth-order central differences (weights -1, 16, -30, 16, -1 over 12 h^2 and
      // -1, 8, 0, -8, 1 over 12 h): the mass centre's acceleration, the angular one.
      const V3 a = (1.0 / (12 * h * h)) * (16 * (bp.com[k] + bm.com[k]) - 30 * b0.com[k] - (bpp.com[k] + bmm.com[k]));
      const V3 alpha = (1.0 / (12 * h)) * (8 * (bp.omega[k] - bm.omega[k]) - (bpp.omega[k] - bmm.omega[k]));
      const V3 w = b0.omega[k];
      const V3 inertia_torque = inertia_times(p, k, q, alpha) + cross(w, inertia_times(p, k, q, w));
      residual[r] +=
          dot(mass[k] * gravity - mass[k] * a, partial_v) + dot(applied_torque[k] - inertia_torque, here.omega[k]);
    }
  }
  return residual;
}

Speeds plant_speed_rates(const PlantParams& p, const PlantState& s, double tau_l, double tau_r) {
  const PlantAccel a = plant_accel(p, s, tau_l, tau_r);
  return {a.theta_ddot_rad_s2, a.alpha_ddot_l_rad_s2 + a.theta_ddot_rad_s2,
          a.alpha_ddot_r_rad_s2 + a.theta_ddot_rad_s2};
}

PlantState random_state(Rng& rng) {
  PlantState s;
  s.psi_rad = rng.uniform(-3, 3), s.theta_rad = rng.uniform(-0.6, 0.6), s.theta_dot_rad_s = rng.uniform(-3, 3);
  s.alpha_dot_l_rad_s = rng.uniform(-8, 8), s.alpha_dot_r_rad_s = rng.uniform(-8, 8);
  return s;
}

// At the plant's accelerations every equation holds, turning or not, tilted or not. The
// differences are accurate to ~1e-9 N m; the loads are ~0.5 N m (m g l, the torques).
TEST(PlantResiduals, KanesEquationsHoldAtThePlantsAccelerations) {
  const PlantParams p;
  Rng rng(11);
  double worst = 0;
  for (int i = 0; i < 500; ++i) {
    const PlantState s = random_state(rng);
    const double tl = rng.uniform(-0.3, 0.3), tr = rng.uniform(-0.3, 0.3);
    const auto res = kane_residuals_nm(p, s, plant_speed_rates(p, s, tl, tr), tl, tr);
    for (int r = 0; r < 3; ++r) {
      worst = std::max(worst, std::fabs(res[r]));
      ASSERT_LT(std::fabs(res[r]), 1e-7) << "state " << i << ", equation " << r;
    }
  }
  std::printf("Kane residuals: worst %.2g N m over 500 states\n", worst);
}

// The residuals can fail: accelerations off by what a missing term would cost (the
// Chaplygin term's 0.2 rad/s^2 of yaw at a modest turn, or 1e-3 rad/s^2 of pitch) leave a
// residual far above the 1e-7 tolerance, in the equations that term belongs to. (Dropping
// the Chaplygin term from plant.cpp leaves 3e-4 N m.)
TEST(PlantResiduals, AWrongAccelerationShowsInItsEquation) {
  const PlantParams p;
  Rng rng(12);
  const PlantState s = random_state(rng);
  const Speeds right = plant_speed_rates(p, s, 0.1, 0.05);
  const double dr = 0.2 * p.track_width_m / (2 * p.wheel_radius_m);  // 0.2 rad/s^2 of yaw, as wheel spins
  const auto yawed = kane_residuals_nm(p, s, right + Speeds{0, -dr, dr}, 0.1, 0.05);
  EXPECT_GT(std::fabs(yawed[1]), 100 * 1e-7);
  EXPECT_GT(std::fabs(yawed[2]), 100 * 1e-7);
  const auto pitched = kane_residuals_nm(p, s, right + Speeds{1e-3, 0, 0}, 0.1, 0.05);
  EXPECT_GT(std::fabs(pitched[0]), 10 * 1e-7);
}

}  // namespace
}  // namespace magnav::sim
