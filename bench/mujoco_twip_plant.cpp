// MuJoCo's side of the equal-accuracy comparison (bench/twip_manoeuvre.hpp), the peer of
// bench/magnav_twip_plant.cpp: Debian's libmujoco simulating the same plant (sim/plant.hpp's
// defaults) as a free body on two hinged wheels rolling on a floor by contact, at the step
// and by the integrator asked for, MuJoCo's defaults otherwise. Only the plant, as on
// magnav's side.
//   magnav_bench_mujoco_plant [--integrator euler|rk4|implicit] sweep | run STEP_MS RUNS
// euler (MuJoCo's default, semi-implicit) is the fastest of the three at equal accuracy on
// this manoeuvre: rk4 costs about 4 times as much a step and needs half as many; implicit is
// as accurate as euler and dearer.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <mujoco/mujoco.h>

#include "bench/twip_manoeuvre.hpp"
#include "sim/plant.hpp"

namespace {

std::string twip_mjcf(const magnav::sim::PlantParams& p) {
  char buf[4096];
  const double J = p.wheel_inertia_kg_m2, half = p.track_width_m / 2;
  std::snprintf(buf, sizeof buf,
                "<mujoco>\n<option timestep=\"0.002\" gravity=\"0 0 %.17g\"/>\n"
                "<worldbody>\n<geom type=\"plane\" size=\"50 50 1\" friction=\"1.5 0 0\"/>\n"
                "<body pos=\"0 0 %.17g\"><freejoint/>\n"
                "<inertial pos=\"0 0 %.17g\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>\n"
                "<body pos=\"0 %.17g 0\"><joint name=\"l\" type=\"hinge\" axis=\"0 1 0\"/>"
                "<geom type=\"sphere\" size=\"%.17g\" mass=\"%.17g\"/><inertial pos=\"0 0 0\" mass=\"%.17g\" "
                "diaginertia=\"%.17g %.17g %.17g\"/></body>\n"
                "<body pos=\"0 %.17g 0\"><joint name=\"r\" type=\"hinge\" axis=\"0 1 0\"/>"
                "<geom type=\"sphere\" size=\"%.17g\" mass=\"%.17g\"/><inertial pos=\"0 0 0\" mass=\"%.17g\" "
                "diaginertia=\"%.17g %.17g %.17g\"/></body>\n"
                "</body>\n</worldbody>\n<actuator><motor joint=\"l\"/><motor joint=\"r\"/></actuator>\n</mujoco>\n",
                -p.gravity_m_s2, p.wheel_radius_m, p.com_height_m, p.body_mass_kg, p.roll_inertia_kg_m2,
                p.pitch_inertia_kg_m2, p.yaw_inertia_kg_m2, half, p.wheel_radius_m, p.wheel_mass_kg, p.wheel_mass_kg,
                J / 2, J, J / 2, -half, p.wheel_radius_m, p.wheel_mass_kg, p.wheel_mass_kg, J / 2, J, J / 2);
  return buf;
}

// qpos: the free joint's position (0..2) and quaternion w x y z (3..6), then the wheels'
// hinges (7, 8: left at +y, right at -y). qvel: linear velocity (0..2, world frame), angular
// velocity (3..5, the body's frame), the hinges' rates relative to the body (6, 7).
class MujocoPlantEngine {
 public:
  MujocoPlantEngine(mjModel* m, const magnav::sim::PlantParams& p) : m_(m), d_(mj_makeData(m)), r_(p.wheel_radius_m) {}
  ~MujocoPlantEngine() { mj_deleteData(d_); }
  MujocoPlantEngine(const MujocoPlantEngine&) = delete;
  MujocoPlantEngine& operator=(const MujocoPlantEngine&) = delete;
  void reset() {
    mj_resetData(m_, d_);
    d_->qpos[3] = std::cos(magnav::bench::kInitialTiltRad / 2),
    d_->qpos[5] = std::sin(magnav::bench::kInitialTiltRad / 2);
    mj_forward(m_, d_);
  }
  magnav::bench::TwipObservation observe() const {
    const double* q = d_->qpos + 3;  // w x y z; yaw-pitch-roll angles of the body
    const double sin_pitch = std::fmax(-1.0, std::fmin(1.0, 2.0 * (q[0] * q[2] - q[3] * q[1])));
    magnav::bench::TwipObservation o;
    o.x_m = d_->qpos[0], o.y_m = d_->qpos[1];
    o.pitch_rad = std::asin(sin_pitch);
    o.heading_rad = std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
    // With little roll, the body-frame rates are pitch' about y and heading' cos(pitch) about z.
    o.pitch_rate_rad_s = d_->qvel[4];
    o.yaw_rate_rad_s = d_->qvel[5] / std::cos(o.pitch_rad);
    o.wheel_rate_rad_s = 0.5 * (d_->qvel[6] + d_->qvel[7]) + o.pitch_rate_rad_s;
    return o;
  }
  void step(double dt, magnav::bench::WheelTorques tau) {
    m_->opt.timestep = dt;
    d_->ctrl[0] = tau.left_n_m, d_->ctrl[1] = tau.right_n_m;
    mj_step(m_, d_);
  }

 private:
  mjModel* m_;
  mjData* d_;
  double r_;
};

}  // namespace

int main(int argc, char** argv) {
  int integrator = mjINT_EULER;
  if (argc > 2 && std::string(argv[1]) == "--integrator") {
    const std::string name = argv[2];
    integrator = name == "euler" ? mjINT_EULER : name == "rk4" ? mjINT_RK4 : name == "implicit" ? mjINT_IMPLICIT : -1;
    if (integrator < 0) {
      std::fprintf(stderr, "magnav_bench_mujoco_plant: --integrator wants euler, rk4 or implicit, got '%s'\n", argv[2]);
      return 2;
    }
    argv[2] = argv[0], argc -= 2, argv += 2;
  }
  const magnav::sim::PlantParams p;
  const std::string xml = twip_mjcf(p);
  char err[1000] = "";
  // The model from memory (MuJoCo 2.2's virtual file system): no file to write or clean up.
  auto* vfs = new mjVFS;
  mj_defaultVFS(vfs);
  mj_makeEmptyFileVFS(vfs, "twip.xml", static_cast<int>(xml.size()));
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs, "twip.xml")], xml.data(), xml.size());
  mjModel* m = mj_loadXML("twip.xml", vfs, err, sizeof err);
  if (!m) {
    std::fprintf(stderr, "magnav_bench_mujoco_plant: %s\n", err);
    return 1;
  }
  m->opt.integrator = integrator;
  int rc = 0;
  {
    MujocoPlantEngine engine(m, p);
    rc = magnav::bench::manoeuvre_main("magnav_bench_mujoco_plant", argc, argv, engine, p.wheel_radius_m);
  }
  mj_deleteModel(m);
  mj_deleteVFS(vfs);
  delete vfs;
  return rc;
}
