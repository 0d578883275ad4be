#include "sim/plant.hpp"

#include <cmath>

namespace magnav::sim {

PlantCoefficients plant_coefficients(const PlantParams& p) {
  const double m = p.body_mass_kg, l = p.com_height_m, r = p.wheel_radius_m, d = p.track_width_m;
  PlantCoefficients k;
  k.A = (m + 2 * p.wheel_mass_kg) * r * r + 2 * p.wheel_inertia_kg_m2;
  k.B = m * l * r;
  k.C = p.pitch_inertia_kg_m2 + m * l * l;
  k.mgl = m * p.gravity_m_s2 * l;
  k.I_tilt = p.roll_inertia_kg_m2 - p.yaw_inertia_kg_m2 + m * l * l;
  k.half_track_over_r = d / (2 * r);
  k.wheel_yaw_inertia = p.wheel_inertia_kg_m2 * d * d / (2 * r * r);
  k.ml = m * l;
  k.r_over_d = r / d;
  k.yaw_cos2 = p.yaw_inertia_kg_m2;
  k.yaw_sin2 = p.roll_inertia_kg_m2 + m * l * l;
  k.yaw_const = 2 * p.wheel_mass_kg * (d / 2) * (d / 2) + p.wheel_inertia_kg_m2;
  return k;
}

PlantAccel plant_accel(const PlantParams& p, const PlantState& s, double tau_l, double tau_r) {
  return plant_accel(p, plant_coefficients(p), s, tau_l, tau_r, sincos_of(s.theta_rad));
}

double pitch_accel_for_wheel_accel(const PlantParams& p, const PlantState& s, double alpha_bar_ddot) {
  const PlantCoefficients k = plant_coefficients(p);
  const double sn = std::sin(s.theta_rad), cs = std::cos(s.theta_rad);
  const double psi_dot = yaw_rate_rad_s(p, s);
  const double rhs = k.mgl * sn + k.B * sn * (s.theta_dot_rad_s * s.theta_dot_rad_s + psi_dot * psi_dot) +
                     k.I_tilt * psi_dot * psi_dot * sn * cs - (k.A + k.B * cs) * alpha_bar_ddot;
  return rhs / (k.A + 2 * k.B * cs + k.C);
}

double plant_energy_j(const PlantParams& p, const PlantState& s) {
  const PlantCoefficients k = plant_coefficients(p);
  const double cs = std::cos(s.theta_rad);
  const double phi_dot = plant_phi_dot(s);
  const double psi_dot = yaw_rate_rad_s(p, s);
  const double kinetic =
      0.5 * k.A * phi_dot * phi_dot + k.B * cs * phi_dot * s.theta_dot_rad_s +
      0.5 * k.C * s.theta_dot_rad_s * s.theta_dot_rad_s +
      0.5 * (plant_yaw_inertia(k, std::sin(s.theta_rad), cs) + k.wheel_yaw_inertia) * psi_dot * psi_dot;
  return kinetic + k.mgl * cs;
}

PlantState plant_derivative(const PlantParams& p, const PlantState& s, double tau_l, double tau_r) {
  return plant_derivative(p, plant_coefficients(p), s, tau_l, tau_r, sincos_of(s.theta_rad), sincos_of(s.psi_rad));
}

}  // namespace magnav::sim
