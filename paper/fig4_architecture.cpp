#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/format.hpp"
#include "firmware/params.hpp"
#include "paper/paper_figures.hpp"
#include "paper/schematic.hpp"
#include "render/plot.hpp"

namespace magnav::paper {

namespace {

enum class Task { balance, navigation, none };

// One line of a block: a symbol and the firmware parameter it shows (with the table's
// unit, unless the value is a plain count).
struct ParamRef {
  const char* symbol;
  const char* path;
  bool unit = true;
};

// A block of the cascade: its layer (column) and row, and which task runs it. Its lines are
// the firmware's own parameters.
struct Block {
  std::vector<std::string> title;
  int column;
  double row;
  Task task;
  std::vector<ParamRef> params;
};

// The cascade as firmware/balance_task.cpp and navigation_task.cpp run it.
const std::vector<Block> kBlocks = {
    {{"MPU6050 +", "complementary filter"},
     0,
     1,
     Task::balance,
     {{"τ", "estimation.filter_tau_s"}, {"accel. compensation", "estimation.accel_compensation", false}}},
    {{"Hall array:", "weighted average"},
     0,
     2,
     Task::navigation,
     {{"channels", "hall.channels", false},
      {"oversampling", "hall.oversample", false},
      {"noise floor", "hall.noise_floor", false}}},
    {{"Speed PI"},
     1,
     0,
     Task::balance,
     {{"cruise", "balance.cruise_speed_mm_s"},
      {"K_p", "balance.speed_kp_deg_per_mm_s"},
      {"K_i", "balance.speed_ki_deg_per_mm"},
      {"tilt limit", "balance.max_tilt_deg"}}},
    {{"Pitch PD"},
     1,
     1,
     Task::balance,
     {{"K_p", "balance.kp_mm_s2_per_deg"},
      {"K_d", "balance.kd_mm_s2_per_dps"},
      {"accel. limit", "balance.max_accel_mm_s2"}}},
    {{"Steering PD"},
     1,
     2,
     Task::navigation,
     {{"K_p", "steering.kp_mm_s_per_mm"},
      {"K_d", "steering.kd_mm_s_per_mm_per_s"},
      {"D filter τ", "steering.d_filter_tau_s"},
      {"limit", "steering.max_mm_s"}}},
    {{"PID signal mixer"},
     2,
     1,
     Task::balance,
     {{"speed limit", "balance.max_speed_mm_s"}, {"track", "geometry.track_width_mm"}}},
    {{"Step generation", "(A4988)"},
     2,
     2,
     Task::balance,
     {{"microsteps", "motor.microsteps", false},
      {"full steps/rev", "motor.full_steps_per_rev", false},
      {"wheel r", "geometry.wheel_radius_mm"},
      {"max rate", "motor.max_step_rate_sps"}}},
    {{"TWIP", "NEMA 17s, wheels, body"}, 3, 1.5, Task::none, {}},
};

const char* const kLayers[] = {"Perception", "Control logic", "Actuation", "Robot"};

// "symbol = value unit", the value read through the declared table (so a path that is not
// a firmware parameter is a programming error, not a figure that silently drifts).
std::string param_line(const fw::FirmwareParams& params, const ParamRef& ref) {
  std::size_t n = 0;
  const fw::ParamSpec* table = fw::param_table(&n);
  fw::FirmwareParams p = params;  // the accessors take a mutable struct
  for (std::size_t i = 0; i < n; ++i) {
    const fw::ParamSpec& s = table[i];
    if (std::string(s.path) != ref.path) continue;
    const std::string unit = ref.unit && s.unit[0] ? std::string(" ") + s.unit : std::string();
    switch (s.type) {
      case fw::ParamType::real:
        return format("%s = %g", ref.symbol, static_cast<double>(*s.real(p))) + unit;
      case fw::ParamType::integer:
        return format("%s = %d", ref.symbol, *s.integer(p)) + unit;
      default:
        break;
    }
  }
  throw std::logic_error(std::string("Fig. 4 names ") + ref.path + ", not a scalar of the firmware's parameter table");
}

Rgb fill_of(Task t) {
  switch (t) {
    case Task::balance:
      return {253, 231, 205};
    case Task::navigation:
      return {214, 232, 248};
    case Task::none:
      return {232, 232, 232};
  }
  return {255, 255, 255};
}

enum class Side { above, below, right, left };

// An orthogonal connector through `pts`, the arrowhead on the last point, `label` on the
// `side` of the segment starting at point `at`.
void connector(Canvas& c, const std::vector<cv::Point2d>& pts, const std::string& label, std::size_t at, Side side,
               double size) {
  c.polyline(std::vector<cv::Point2d>(pts.begin(), pts.end() - 1), palette::black, 2.2);
  arrow(c, pts[pts.size() - 2], pts.back(), palette::black, size * 1.1);
  const cv::Point2d a = pts[at], b = pts[at + 1], mid = (a + b) / 2;
  const double t = size * 0.8;
  switch (side) {
    case Side::above:
      c.text({mid.x, std::min(a.y, b.y) - size * 0.3}, label, t, palette::black, Align::center);
      break;
    case Side::below:
      c.text({mid.x, std::max(a.y, b.y) + size * 0.95}, label, t, palette::black, Align::center);
      break;
    case Side::right:
      c.text({mid.x + size * 0.3, mid.y + size * 0.3}, label, t, palette::black, Align::left);
      break;
    case Side::left:
      c.text({mid.x - size * 0.3, mid.y + size * 0.3}, label, t, palette::black, Align::right);
      break;
  }
}

}  // namespace

void draw_fig4_architecture(Canvas& c, const fw::FirmwareParams& fw) {
  const render::PlotStyle st = render::PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), m = st.font_px, size = st.small_px * 0.75, line = size * 1.25;
  c.text({m * 0.5, m * 1.3}, "Cascaded control, gains and rates read from the firmware's parameter table", st.font_px,
         palette::black, Align::left, false, true);
  const double top = m * 3.9, bottom = H - m * 4.8;
  const double col_w = (W - m) / 4, row_h = (bottom - top) / 3;
  // The layer bands and their names.
  for (int k = 0; k < 4; ++k) {
    const double x = m * 0.5 + k * col_w;
    if (k % 2 == 0) c.rect({x, top - m * 1.4, col_w, bottom - top + m * 1.6}, {247, 247, 247});
    c.text({x + col_w / 2, top - m * 0.5}, kLayers[k], st.small_px, palette::grey, Align::center, false, true);
  }

  // The blocks, each sized to its lines.
  std::vector<cv::Rect2d> box;
  for (const Block& b : kBlocks) {
    std::vector<std::string> lines;
    for (const ParamRef& p : b.params) lines.push_back(param_line(fw, p));
    double w = 0;
    for (const std::string& t : b.title) w = std::max(w, c.text_width(t, size, true));
    for (const std::string& t : lines) w = std::max(w, c.text_width(t, size * 0.85));
    w = std::min(w + size * 1.4, col_w * 0.9);
    const double h = line * (static_cast<double>(b.title.size() + lines.size()) + 0.7);
    const double cx = m * 0.5 + (b.column + 0.5) * col_w, cy = top + (b.row + 0.5) * row_h;
    box.push_back({cx - w / 2, cy - h / 2, w, h});
    const cv::Rect2d& r = box.back();
    c.rect(r, fill_of(b.task));
    c.rect_outline(r, palette::black, 2.0);
    double y = r.y + line * 0.35 + size;
    for (const std::string& t : b.title)
      c.text({cx, y}, t, size, palette::black, Align::center, false, true), y += line;
    for (const std::string& t : lines) c.text({cx, y}, t, size * 0.85, palette::black, Align::center), y += line;
  }
  auto left = [&](int i) { return cv::Point2d{box[i].x, box[i].y + box[i].height / 2}; };
  auto right = [&](int i) { return cv::Point2d{box[i].x + box[i].width, box[i].y + box[i].height / 2}; };
  auto above = [&](int i) { return cv::Point2d{box[i].x + box[i].width / 2, box[i].y}; };
  auto under = [&](int i) { return cv::Point2d{box[i].x + box[i].width / 2, box[i].y + box[i].height}; };
  const int imu = 0, hall = 1, speed = 2, pitch = 3, steer = 4, mixer = 5, steps = 6, robot = 7;

  // The signals between them.
  connector(c, {right(imu), left(pitch)}, "θ, dθ/dt", 0, Side::above, size);
  connector(c, {under(speed), above(pitch)}, "θ_ref", 0, Side::right, size);
  connector(c, {right(hall), left(steer)}, "e_pos (mm)", 0, Side::above, size);
  connector(c, {right(pitch), left(mixer)}, "v = ∫a dt", 0, Side::above, size);
  const double gap2 = (right(steer).x + box[mixer].x) / 2;
  const cv::Point2d into_mixer{box[mixer].x, left(mixer).y + line};
  connector(c, {right(steer), {gap2, right(steer).y}, {gap2, into_mixer.y}, into_mixer}, "Δv", 1, Side::right, size);
  connector(c, {under(mixer), above(steps)}, "v_L, v_R", 0, Side::right, size);
  const double gap3 = (right(steps).x + box[robot].x) / 2;
  connector(c, {right(steps), {gap3, right(steps).y}, {gap3, left(robot).y}, left(robot)}, "STEP/DIR", 1, Side::right,
            size);
  // The speed measured from the step rates back to the speed loop.
  connector(c, {above(mixer), {above(mixer).x, right(speed).y}, right(speed)}, "v (from the step rates)", 1,
            Side::above, size);
  // The robot's outputs back to the sensors: the strip's field to the array, pitch and rate to the IMU.
  const cv::Point2d out = under(robot);
  const double lane_field = bottom + m * 1.3, lane_imu = bottom + m * 2.7, x_field = m * 0.5 + size * 2.6,
               x_imu = m * 0.5 + size;
  connector(c, {out, {out.x, lane_field}, {x_field, lane_field}, {x_field, left(hall).y}, left(hall)},
            "strip field → ADC", 1, Side::above, size);
  connector(c, {{out.x + size, out.y}, {out.x + size, lane_imu}, {x_imu, lane_imu}, {x_imu, left(imu).y}, left(imu)},
            "pitch rate and acceleration → I²C", 1, Side::above, size);

  // Which core runs what, at the rates the firmware declares.
  const double ly = H - m * 0.5;
  double lx = m * 0.5;
  for (Task t : {Task::balance, Task::navigation}) {
    c.rect({lx, ly - size * 0.9, size * 1.6, size}, fill_of(t));
    c.rect_outline({lx, ly - size * 0.9, size * 1.6, size}, palette::black, 1.2);
    const std::string what = t == Task::balance
                                 ? format("core 0: balance task, %g Hz", static_cast<double>(fw.balance.rate_hz))
                                 : format("core 1: navigation task, %g Hz (Δv to core 0 through a queue)",
                                          static_cast<double>(fw.steering.rate_hz));
    c.text({lx + size * 2.0, ly}, what, size, palette::black, Align::left);
    lx += size * 2.6 + c.text_width(what, size) + m;
  }
}

}  // namespace magnav::paper
