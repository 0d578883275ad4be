#include "sim/plant.hpp"

#include <cmath>

namespace magnav::sim {

namespace {

struct Coefficients {
  double A, B, C, mgl, I_tilt;  // I_tilt = I1 - I3 + m l^2
};

Coefficients coefficients(const PlantParams& p) {
  const double m = p.body_mass_kg, l = p.com_height_m, r = p.wheel_radius_m;
  return {(m + 2 * p.wheel_mass_kg) * r * r + 2 * p.wheel_inertia_kg_m2, m * l * r,
          p.pitch_inertia_kg_m2 + m * l * l, m * p.gravity_m_s2 * l,
          p.roll_inertia_kg_m2 - p.yaw_inertia_kg_m2 + m * l * l};
}

// Yaw inertia of the whole robot about the vertical through the axle centre; the wheels
// count as point masses at +-d/2 plus their inertia about a diameter (J / 2 each).
double yaw_inertia(const PlantParams& p, double s, double c) {
  const double half = p.track_width_m / 2;
  const double body = p.yaw_inertia_kg_m2 * c * c + (p.roll_inertia_kg_m2 + p.body_mass_kg * p.com_height_m * p.com_height_m) * s * s;
  return body + 2 * p.wheel_mass_kg * half * half + p.wheel_inertia_kg_m2;
}

// Mean absolute wheel rate.
double phi_dot_of(const PlantState& s) { return 0.5 * (s.alpha_dot_l + s.alpha_dot_r) + s.theta_dot; }

}  // namespace

double forward_speed_m_s(const PlantParams& p, const PlantState& s) {
  return p.wheel_radius_m * phi_dot_of(s);
}

double yaw_rate_rad_s(const PlantParams& p, const PlantState& s) {
  const double differential = p.wheel_radius_m * (s.alpha_dot_r - s.alpha_dot_l) / p.track_width_m;
  if (p.wheel_radius_mismatch == 0.0) return differential;
  return differential + p.wheel_radius_mismatch * p.wheel_radius_m * phi_dot_of(s) / p.track_width_m;
}

PlantAccel plant_accel(const PlantParams& p, const PlantState& s, double tau_l, double tau_r) {
  return plant_accel(p, s, tau_l, tau_r, sincos_of(s.theta));
}

PlantAccel plant_accel(const PlantParams& p, const PlantState& s, double tau_l, double tau_r, const SinCos& theta) {
  const Coefficients k = coefficients(p);
  const double sn = theta.s, cs = theta.c;
  const double psi_dot = yaw_rate_rad_s(p, s);
  const double tau_sum = tau_l + tau_r;
  // [A, B cos; B cos, C] [phi''; th''] = [f1; f2]
  const double f1 = tau_sum + k.B * sn * (s.theta_dot * s.theta_dot + psi_dot * psi_dot);
  const double f2 = k.mgl * sn + k.I_tilt * sn * cs * psi_dot * psi_dot - tau_sum;
  const double m12 = k.B * cs;
  const double det = k.A * k.C - m12 * m12;
  const double phi_ddot = (f1 * k.C - m12 * f2) / det;
  const double theta_ddot = (k.A * f2 - m12 * f1) / det;
  // Yaw: d/dt(I_psi psi') = torque from the wheel forces; the wheels' spin inertia adds.
  const double d = p.track_width_m, r = p.wheel_radius_m;
  const double i_psi = yaw_inertia(p, sn, cs);
  const double di_psi = 2 * k.I_tilt * sn * cs;
  // The COM sits l sin(th) ahead of the axle: yawing with forward speed v costs
  // m l sin(th) v psi' (the Chaplygin-sleigh coupling; the centrifugal force in f1 is its twin).
  const double v = r * phi_dot_of(s);
  const double psi_ddot = ((tau_r - tau_l) * d / (2 * r) - di_psi * s.theta_dot * psi_dot -
                           p.body_mass_kg * p.com_height_m * sn * v * psi_dot) /
                          (i_psi + p.wheel_inertia_kg_m2 * d * d / (2 * r * r));
  // Absolute wheel accelerations from the mean and the yaw, then relative to the body.
  const double half_diff = psi_ddot * d / (2 * r);
  PlantAccel a;
  a.theta_ddot = theta_ddot;
  a.alpha_ddot_l = phi_ddot - half_diff - theta_ddot;
  a.alpha_ddot_r = phi_ddot + half_diff - theta_ddot;
  return a;
}

double pitch_accel_for_wheel_accel(const PlantParams& p, const PlantState& s, double alpha_bar_ddot) {
  const Coefficients k = coefficients(p);
  const double sn = std::sin(s.theta), cs = std::cos(s.theta);
  const double psi_dot = yaw_rate_rad_s(p, s);
  const double rhs = k.mgl * sn + k.B * sn * (s.theta_dot * s.theta_dot + psi_dot * psi_dot) +
                     k.I_tilt * psi_dot * psi_dot * sn * cs - (k.A + k.B * cs) * alpha_bar_ddot;
  return rhs / (k.A + 2 * k.B * cs + k.C);
}

double plant_energy_j(const PlantParams& p, const PlantState& s) {
  const Coefficients k = coefficients(p);
  const double cs = std::cos(s.theta);
  const double phi_dot = phi_dot_of(s);
  const double psi_dot = yaw_rate_rad_s(p, s);
  const double d = p.track_width_m, r = p.wheel_radius_m;
  const double kinetic = 0.5 * k.A * phi_dot * phi_dot + k.B * cs * phi_dot * s.theta_dot + 0.5 * k.C * s.theta_dot * s.theta_dot +
                         0.5 * (yaw_inertia(p, std::sin(s.theta), cs) + p.wheel_inertia_kg_m2 * d * d / (2 * r * r)) * psi_dot * psi_dot;
  return kinetic + k.mgl * cs;
}

PlantState plant_derivative(const PlantParams& p, const PlantState& s, double tau_l, double tau_r) {
  return plant_derivative(p, s, tau_l, tau_r, sincos_of(s.theta), sincos_of(s.psi));
}

PlantState plant_derivative(const PlantParams& p, const PlantState& s, double tau_l, double tau_r, const SinCos& theta,
                            const SinCos& psi) {
  const PlantAccel a = plant_accel(p, s, tau_l, tau_r, theta);
  const double v = forward_speed_m_s(p, s);
  PlantState d;
  d.x = v * psi.c;
  d.y = v * psi.s;
  d.psi = yaw_rate_rad_s(p, s);
  d.theta = s.theta_dot;
  d.theta_dot = a.theta_ddot;
  d.alpha_l = s.alpha_dot_l;
  d.alpha_r = s.alpha_dot_r;
  d.alpha_dot_l = a.alpha_ddot_l;
  d.alpha_dot_r = a.alpha_ddot_r;
  return d;
}

}  // namespace magnav::sim
