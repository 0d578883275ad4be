// magnav's side of the equal-accuracy comparison (bench/twip_manoeuvre.hpp): the
// simulator's plant (sim/plant.hpp) stepped as sim/robot_physics.cpp steps it: one RK4 step
// with the coefficients computed once and the stages' trig rotated from the step start's
// (which is libm's here, where the simulator carries it over from the last step).
// Only the plant: no sensors, firmware, stepper model or telemetry, as the MuJoCo peer
// (bench/mujoco_twip_plant.cpp) has none.
//   magnav_bench_plant sweep | run STEP_MS RUNS
#include "bench/twip_manoeuvre.hpp"
#include "sim/plant.hpp"

namespace {

using namespace magnav;

class MagnavPlantEngine {
 public:
  MagnavPlantEngine() : k_(sim::plant_coefficients(p_)) {}
  const sim::PlantParams& params() const { return p_; }
  void reset() {
    s_ = sim::PlantState{};
    s_.theta_rad = bench::kInitialTiltRad;
  }
  bench::TwipObservation observe() const {
    bench::TwipObservation o;
    o.x_m = s_.x_m, o.y_m = s_.y_m, o.heading_rad = s_.psi_rad, o.yaw_rate_rad_s = sim::yaw_rate_rad_s(p_, s_);
    o.pitch_rad = s_.theta_rad, o.pitch_rate_rad_s = s_.theta_dot_rad_s, o.wheel_rate_rad_s = sim::plant_phi_dot(s_);
    return o;
  }
  void step(double dt, bench::WheelTorques tau) {
    auto held = [&](const sim::PlantState&, int, double& tl, double& tr) { tl = tau.left_n_m, tr = tau.right_n_m; };
    s_ = sim::plant_rk4_step(p_, k_, s_, sim::sincos_of(s_.theta_rad), sim::sincos_of(s_.psi_rad), dt, held);
  }

 private:
  sim::PlantParams p_;
  sim::PlantCoefficients k_;
  sim::PlantState s_;
};

}  // namespace

int main(int argc, char** argv) {
  MagnavPlantEngine engine;
  return bench::manoeuvre_main("magnav_bench_plant", argc, argv, engine, engine.params().wheel_radius_m);
}
