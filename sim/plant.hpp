// The robot's body: a two-wheeled inverted pendulum with yaw (TWIP), driven by the
// torques of the two motors, which act between each wheel and the body.
//
// Generalised coordinates: axle position (x, y), heading psi, pitch theta (> 0 leans
// forward), and each wheel's angle alpha relative to the body (the stepper shaft angle).
// Rolling without slip: forward speed v = r (mean alpha_dot + theta_dot), and
// psi_dot = r (alpha_dot_R - alpha_dot_L) / d.
//
// From the Lagrangian, with A = (m + 2 m_w) r^2 + 2 J, B = m l r, C = I2 + m l^2 and
// phi the mean absolute wheel angle, tau_sum = tau_L + tau_R:
//   A phi'' + B cos(th) th''  = tau_sum + B sin(th) (th'^2 + psi'^2)
//   B cos(th) phi'' + C th''  = m g l sin(th) + (I1 - I3 + m l^2) sin(th) cos(th) psi'^2 - tau_sum
// and for yaw, (I_psi(th) + J d^2 / (2 r^2)) psi'' = (tau_R - tau_L) d / (2 r) - I_psi'(th) th' psi'
//   - m l sin(th) v psi'.
// Eliminating tau_sum gives the form in which the wheels' relative acceleration is the
// input (pitch_accel_for_wheel_accel): the motor torque cancels.
#pragma once

#include <array>

#include "sim/sincos_step.hpp"

namespace magnav::sim {

struct PlantParams {
  double body_mass_kg = 1.25;
  double com_height_m = 0.045;           // COM above the axle
  double pitch_inertia_kg_m2 = 0.00366;  // I2, about the COM
  double roll_inertia_kg_m2 = 0.0040;    // I1
  double yaw_inertia_kg_m2 = 0.0036;     // I3
  double wheel_mass_kg = 0.06;
  double wheel_radius_m = 0.042;
  double wheel_inertia_kg_m2 = 5.8e-5;  // J per wheel, rotor included
  double track_width_m = 0.19;
  double gravity_m_s2 = 9.81;
  // (r_right - r_left) / r: wheels ground or worn unequally. The robot curves by
  // mismatch * v / track_width while its wheels turn alike (kinematics to first order; the
  // dynamics' change is second order and left out).
  double wheel_radius_mismatch = 0.0;
};

// The generalised coordinates above and their rates, in SI units as named.
struct PlantState {
  double x_m = 0, y_m = 0, psi_rad = 0;
  double theta_rad = 0, theta_dot_rad_s = 0;
  double alpha_l_rad = 0, alpha_r_rad = 0;
  double alpha_dot_l_rad_s = 0, alpha_dot_r_rad_s = 0;
};

struct PlantAccel {
  double theta_ddot_rad_s2 = 0;
  double alpha_ddot_l_rad_s2 = 0, alpha_ddot_r_rad_s2 = 0;
};

// The mass-matrix terms of the equations above, fixed by the parameters: computed once per
// step, not at every Runge-Kutta stage. I_tilt = I1 - I3 + m l^2.
struct PlantCoefficients {
  double A = 0, B = 0, C = 0, mgl = 0, I_tilt = 0;
  // The ratios each stage would otherwise divide out again: d / 2r, the wheels' share of
  // the yaw inertia J d^2 / 2 r^2, m l, r / d; and the yaw inertia's terms (plant_yaw_inertia).
  double half_track_over_r = 0, wheel_yaw_inertia = 0, ml = 0, r_over_d = 0;
  double yaw_cos2 = 0, yaw_sin2 = 0, yaw_const = 0;
};
PlantCoefficients plant_coefficients(const PlantParams& p);

// Accelerations for given motor torques (N m on each wheel, the body takes the reaction).
PlantAccel plant_accel(const PlantParams& p, const PlantState& s, double tau_l, double tau_r);
// The same with the coefficients and sin/cos of s.theta supplied (inline: every RK stage).
PlantAccel plant_accel(const PlantParams& p, const PlantCoefficients& k, const PlantState& s, double tau_l,
                       double tau_r, const SinCos& theta);

// theta'' when the wheels' mean acceleration relative to the body is prescribed (the
// torque-free form): (A + 2B cos + C) th'' = m g l sin + B sin (th'^2 + psi'^2)
//   + (I1 - I3 + m l^2) psi'^2 sin cos - (A + B cos) alpha_bar''.
double pitch_accel_for_wheel_accel(const PlantParams& p, const PlantState& s, double alpha_bar_ddot);

// Mean absolute wheel rate.
inline double plant_phi_dot(const PlantState& s) {
  return 0.5 * (s.alpha_dot_l_rad_s + s.alpha_dot_r_rad_s) + s.theta_dot_rad_s;
}
inline double forward_speed_m_s(const PlantParams& p, const PlantState& s) {
  return p.wheel_radius_m * plant_phi_dot(s);
}
// psi' = (r / d) (alpha_dot_R - alpha_dot_L), plus the radius mismatch's share of phi'.
inline double plant_yaw_rate(const PlantParams& p, double r_over_d, const PlantState& s) {
  const double differential = r_over_d * (s.alpha_dot_r_rad_s - s.alpha_dot_l_rad_s);
  if (p.wheel_radius_mismatch == 0.0) return differential;
  return differential + p.wheel_radius_mismatch * r_over_d * plant_phi_dot(s);
}
inline double yaw_rate_rad_s(const PlantParams& p, const PlantState& s) {
  return plant_yaw_rate(p, p.wheel_radius_m / p.track_width_m, s);
}

// Kinetic + potential energy (J), potential zero with the COM at axle height.
double plant_energy_j(const PlantParams& p, const PlantState& s);

// Time derivative of the state for motor torques held over the step.
PlantState plant_derivative(const PlantParams& p, const PlantState& s, double tau_l, double tau_r);
// The same with the coefficients and sin/cos of s.theta and s.psi supplied.
PlantState plant_derivative(const PlantParams& p, const PlantCoefficients& k, const PlantState& s, double tau_l,
                            double tau_r, const SinCos& theta, const SinCos& psi);

// Yaw inertia of the whole robot about the vertical through the axle centre (the
// coefficients' yaw terms): the body's I3 cos^2 + (I1 + m l^2) sin^2, the wheels as point
// masses at +-d/2 plus their inertia about a diameter (J / 2 each).
inline double plant_yaw_inertia(const PlantCoefficients& k, double sin_theta, double cos_theta) {
  return k.yaw_cos2 * cos_theta * cos_theta + k.yaw_sin2 * sin_theta * sin_theta + k.yaw_const;
}

inline PlantAccel plant_accel(const PlantParams& p, const PlantCoefficients& k, const PlantState& s, double tau_l,
                              double tau_r, const SinCos& theta) {
  const double sn = theta.s, cs = theta.c;
  const double psi_dot = plant_yaw_rate(p, k.r_over_d, s);
  const double tau_sum = tau_l + tau_r;
  // [A, B cos; B cos, C] [phi''; th''] = [f1; f2]
  const double f1 = tau_sum + k.B * sn * (s.theta_dot_rad_s * s.theta_dot_rad_s + psi_dot * psi_dot);
  const double f2 = k.mgl * sn + k.I_tilt * sn * cs * psi_dot * psi_dot - tau_sum;
  const double m12 = k.B * cs;
  const double inv_det = 1.0 / (k.A * k.C - m12 * m12);
  const double phi_ddot = (f1 * k.C - m12 * f2) * inv_det;
  const double theta_ddot = (k.A * f2 - m12 * f1) * inv_det;
  // Yaw: d/dt(I_psi psi') = torque from the wheel forces; the wheels' spin inertia adds.
  const double i_psi = plant_yaw_inertia(k, sn, cs);
  const double di_psi = 2 * k.I_tilt * sn * cs;
  // The COM sits l sin(th) ahead of the axle: yawing with forward speed v costs
  // m l sin(th) v psi' (the Chaplygin-sleigh coupling; the centrifugal force in f1 is its twin).
  const double v = p.wheel_radius_m * plant_phi_dot(s);
  const double psi_ddot =
      ((tau_r - tau_l) * k.half_track_over_r - di_psi * s.theta_dot_rad_s * psi_dot - k.ml * sn * v * psi_dot) /
      (i_psi + k.wheel_yaw_inertia);
  // Absolute wheel accelerations from the mean and the yaw, then relative to the body.
  const double half_diff = psi_ddot * k.half_track_over_r;
  PlantAccel a;
  a.theta_ddot_rad_s2 = theta_ddot;
  a.alpha_ddot_l_rad_s2 = phi_ddot - half_diff - theta_ddot;
  a.alpha_ddot_r_rad_s2 = phi_ddot + half_diff - theta_ddot;
  return a;
}

inline PlantState plant_derivative(const PlantParams& p, const PlantCoefficients& k, const PlantState& s, double tau_l,
                                   double tau_r, const SinCos& theta, const SinCos& psi) {
  const PlantAccel a = plant_accel(p, k, s, tau_l, tau_r, theta);
  const double v = forward_speed_m_s(p, s);
  PlantState d;
  d.x_m = v * psi.c;
  d.y_m = v * psi.s;
  d.psi_rad = plant_yaw_rate(p, k.r_over_d, s);
  d.theta_rad = s.theta_dot_rad_s;
  d.theta_dot_rad_s = a.theta_ddot_rad_s2;
  d.alpha_l_rad = s.alpha_dot_l_rad_s;
  d.alpha_r_rad = s.alpha_dot_r_rad_s;
  d.alpha_dot_l_rad_s = a.alpha_ddot_l_rad_s2;
  d.alpha_dot_r_rad_s = a.alpha_ddot_r_rad_s2;
  return d;
}

// a + k b, component by component (for Runge-Kutta stages; inline, called at each).
inline PlantState plant_add(const PlantState& a, const PlantState& b, double k) {
  PlantState r;
  r.x_m = a.x_m + k * b.x_m, r.y_m = a.y_m + k * b.y_m, r.psi_rad = a.psi_rad + k * b.psi_rad;
  r.theta_rad = a.theta_rad + k * b.theta_rad, r.theta_dot_rad_s = a.theta_dot_rad_s + k * b.theta_dot_rad_s;
  r.alpha_l_rad = a.alpha_l_rad + k * b.alpha_l_rad, r.alpha_r_rad = a.alpha_r_rad + k * b.alpha_r_rad;
  r.alpha_dot_l_rad_s = a.alpha_dot_l_rad_s + k * b.alpha_dot_l_rad_s,
  r.alpha_dot_r_rad_s = a.alpha_dot_r_rad_s + k * b.alpha_dot_r_rad_s;
  return r;
}

// One classical RK4 step of dt with torques from `torques(state, stage, tau_l, tau_r)` at
// each stage, stage 0..3 being at 0, dt/2, dt/2 and dt into the step. The stages' pitch and
// heading trig is the step start's (theta0, psi0: sin/cos of s.theta and s.psi), rotated
// (sincos_step.hpp).
// `stages`, when given, receives the four stage derivatives (for plant_rk4_dense).
template <class TorqueFn>
PlantState plant_rk4_step(const PlantParams& p, const PlantCoefficients& k, const PlantState& s, const SinCos& theta0,
                          const SinCos& psi0, double dt, TorqueFn torques, PlantState* stages = nullptr) {
  auto f = [&](const PlantState& x, int stage) {
    double tl = 0.0, tr = 0.0;
    torques(x, stage, tl, tr);
    return plant_derivative(p, k, x, tl, tr, sincos_rotated(theta0, x.theta_rad - s.theta_rad),
                            sincos_rotated(psi0, x.psi_rad - s.psi_rad));
  };
  const PlantState k1 = f(s, 0), k2 = f(plant_add(s, k1, dt / 2), 1), k3 = f(plant_add(s, k2, dt / 2), 2),
                   k4 = f(plant_add(s, k3, dt), 3);
  if (stages) stages[0] = k1, stages[1] = k2, stages[2] = k3, stages[3] = k4;
  return plant_add(s, plant_add(plant_add(plant_add(k1, k2, 2.0), k3, 2.0), k4, 1.0), dt / 6.0);
}

// The state a fraction u (0..1) into an RK4 step from s, from its four stage derivatives:
// the method's continuous extension of order 3 (weights b1 = u - 3u^2/2 + 2u^3/3,
// b2 = b3 = u^2 - 2u^3/3, b4 = 2u^3/3 - u^2/2; at u = 1 the step's own result). No
// further evaluation of the plant: a sensor's capture inside a step reads the state here.
inline PlantState plant_rk4_dense(const PlantState& s, const PlantState stages[4], double dt, double u) {
  const double u2 = u * u, u3 = u2 * u;
  const double b1 = u - 1.5 * u2 + u3 * (2.0 / 3.0), b23 = u2 - u3 * (2.0 / 3.0), b4 = u3 * (2.0 / 3.0) - 0.5 * u2;
  PlantState r = plant_add(s, stages[0], dt * b1);
  r = plant_add(r, stages[1], dt * b23);
  r = plant_add(r, stages[2], dt * b23);
  return plant_add(r, stages[3], dt * b4);
}

template <class TorqueFn>
PlantState plant_rk4_step(const PlantParams& p, const PlantState& s, double dt, TorqueFn torques) {
  return plant_rk4_step(p, plant_coefficients(p), s, sincos_of(s.theta_rad), sincos_of(s.psi_rad), dt, torques);
}

}  // namespace magnav::sim
