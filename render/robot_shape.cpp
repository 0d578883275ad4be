#include "render/robot_shape.hpp"

#include <algorithm>
#include <cmath>

namespace magnav::render {

namespace {

using Vec3f = Eigen::Vector3f;

// Colours of the parts (linear RGB, 0-1).
constexpr std::array<float, 3> kDeck{0.90f, 0.90f, 0.88f}, kPcb{0.10f, 0.45f, 0.20f}, kMotor{0.22f, 0.22f, 0.25f},
    kBattery{0.15f, 0.35f, 0.80f}, kEsp32{0.12f, 0.12f, 0.14f}, kBuck{0.20f, 0.32f, 0.72f},
    kDriver{0.75f, 0.15f, 0.20f}, kImu{0.10f, 0.40f, 0.65f}, kSensor{0.95f, 0.70f, 0.10f}, kPost{0.70f, 0.70f, 0.72f};

// Sizes of the parts (mm) from their datasheets or common modules; masses (g) typical of
// them, which together make the scenario's 1.25 kg body (its body_mass note).
constexpr float kWheelHalfWidth = 12;
constexpr float kNema17Half = 21.15f, kNema17HalfLength = 20;  // 42.3 mm square, 40 mm long
constexpr float kDeckHalfThick = 1.5f, kPcbHalfThick = 0.8f;
constexpr float kBatteryHalf[3] = {24, 75, 17.5f};  // 3S 5000 mAh LiPo, lying across the robot
constexpr float kTallestOnPcb = 14;                 // the LM2596 module with its coil
constexpr float kClearance = 2;                     // between parts that must not touch

struct Layout {
  float lead = 1;  // +1: the Hall array at +x (it leads); -1: the IR modules lead
  float deck_half_x = 0, deck_half_y = 0;
  float lower_deck_z = 0;  // centre of the lower deck plate
  float pcb_top_z = 0;
};

void add(std::vector<RobotPart>& parts, std::string label, Vec3f centre, Vec3f half, std::array<float, 3> colour,
         double mass_g) {
  parts.push_back({std::move(label), centre, half, colour, mass_g});
}

// The chassis below the upper deck: motors, lower deck and its boards, the IMU and both
// sensor arrays on their brackets. None of it depends on where the battery goes.
void add_chassis(std::vector<RobotPart>& parts, const RobotLook& k, const Layout& L) {
  const float half_track = static_cast<float>(k.track_width_mm / 2);
  const float motor_y = half_track - kWheelHalfWidth - kClearance - kNema17HalfLength;
  for (float side : {1.0f, -1.0f})
    add(parts, "NEMA 17 stepper", {0, side * motor_y, 0}, {kNema17Half, kNema17HalfLength, kNema17Half}, kMotor, 280);
  const float hx = L.deck_half_x, hy = L.deck_half_y, zd = L.lower_deck_z;
  add(parts, "lower deck", {0, 0, zd}, {hx, hy, kDeckHalfThick}, kDeck, 50);
  const float zp = zd + kDeckHalfThick + kPcbHalfThick;
  add(parts, "PCB", {0, 0, zp}, {hx * 0.7f, hy * 0.55f, kPcbHalfThick}, kPcb, 30);
  const float on_pcb = L.pcb_top_z;
  // The boards on the PCB: the ESP32 just behind the centre, the buck converter and the
  // two drivers ahead of it, side by side, 3 mm apart.
  add(parts, "ESP32", {-17 * L.lead, 0, on_pcb + 5}, {14, 25.5f, 5}, kEsp32, 10);
  add(parts, "LM2596 buck converter", {13.5f * L.lead, 0.26f * hy, on_pcb + kTallestOnPcb / 2},
      {10.5f, 0.24f * hy, kTallestOnPcb / 2}, kBuck, 15);
  for (float x : {10.5f, 28.5f})
    add(parts, "A4988 drivers", {x * L.lead, -0.3f * hy, on_pcb + 6}, {7.5f, 10, 6}, kDriver, 5);
  // The MPU6050 breakout at the chassis centre, on a spacer under the lower deck.
  const float zi = static_cast<float>(k.imu_height_mm), deck_bottom = zd - kDeckHalfThick;
  add(parts, "MPU6050 IMU", {0, 0, zi}, {8, 10.5f, kPcbHalfThick}, kImu, 3);
  if (deck_bottom - (zi + kPcbHalfThick) > 0.5f)
    add(parts, "", {0, 0, 0.5f * (deck_bottom + zi + kPcbHalfThick)}, {3, 3, 0.5f * (deck_bottom - zi - kPcbHalfThick)},
        kPost, 1);

  // The sensor arrays at the chassis ends, their faces at the mount height above the floor,
  // each on a board hung from the lower deck by a bracket.
  const float face_z = static_cast<float>(k.sensor_height_mm - k.wheel_radius_mm);
  const float end_x = static_cast<float>(k.lookahead_mm);
  for (int array = 0; array < 2; ++array) {
    const bool hall = array == 0;
    const float sign = hall ? L.lead : -L.lead;
    const std::vector<double>& ys = hall ? k.hall_positions_mm : k.ir_positions_mm;
    const float chip_half_z = hall ? 1.5f : 3.5f;  // SS49E TO-92S; TCRT5000
    const Vec3f chip_half = hall ? Vec3f{1.5f, 2, chip_half_z} : Vec3f{2.9f, 5.1f, chip_half_z};
    float span = 0;
    for (double y : ys) {
      add(parts, hall ? "SS49E Hall array" : "TCRT5000 IR modules",
          {sign * end_x, static_cast<float>(y), face_z + chip_half_z}, chip_half, kSensor, hall ? 1 : 3);
      span = std::max(span, static_cast<float>(std::abs(y)) + chip_half.y());
    }
    const float board_z = face_z + 2 * chip_half_z + kPcbHalfThick;
    const float inner_x = hx - 3, outer_x = end_x + 5;
    add(parts, "", {sign * 0.5f * (inner_x + outer_x), 0, board_z},
        {0.5f * (outer_x - inner_x), span + 4, kPcbHalfThick}, kPcb, 8);
    const float bracket_bottom = board_z + kPcbHalfThick;
    add(parts, "", {sign * (hx - 1.5f), 0, 0.5f * (bracket_bottom + deck_bottom)},
        {1.5f, 10, 0.5f * (deck_bottom - bracket_bottom)}, kPost, 5);
  }
}

// The battery with its centre `battery_z` above the axle, the upper deck under it and the
// four posts between the decks.
void add_upper(std::vector<RobotPart>& parts, const Layout& L, float battery_z) {
  const float deck_z = battery_z - kBatteryHalf[2] - kDeckHalfThick;
  const float lower_top = L.lower_deck_z + kDeckHalfThick, upper_bottom = deck_z - kDeckHalfThick;
  for (float sx : {1.0f, -1.0f})
    for (float sy : {1.0f, -1.0f})
      add(parts, "", {sx * (L.deck_half_x - 6), sy * (L.deck_half_y - 6), 0.5f * (lower_top + upper_bottom)},
          {3, 3, 0.5f * (upper_bottom - lower_top)}, kPost, 10);
  add(parts, "upper deck", {0, 0, deck_z}, {L.deck_half_x, L.deck_half_y, kDeckHalfThick}, kDeck, 50);
  add(parts, "12 V 5000 mAh battery", {0, 0, battery_z},
      {kBatteryHalf[0], std::min(kBatteryHalf[1], L.deck_half_y - 2), kBatteryHalf[2]}, kBattery, 400);
}

double com_height_mm(const std::vector<RobotPart>& parts) {
  double m = 0, mz = 0;
  for (const RobotPart& p : parts) m += p.mass_g, mz += p.mass_g * p.centre_mm.z();
  return mz / m;
}

}  // namespace

const RobotPart* RobotShape::find(const std::string& label) const {
  for (const RobotPart& p : parts)
    if (p.label == label) return &p;
  return nullptr;
}

RobotShape robot_shape(const RobotLook& k) {
  Layout L;
  L.lead = k.magnetic ? 1.0f : -1.0f;
  L.deck_half_x = static_cast<float>(k.lookahead_mm) - 14;
  L.deck_half_y = static_cast<float>(k.track_width_mm / 2) - kWheelHalfWidth - 6;
  L.lower_deck_z = kNema17Half + kClearance + kDeckHalfThick;
  L.pcb_top_z = L.lower_deck_z + kDeckHalfThick + 2 * kPcbHalfThick;
  std::vector<RobotPart> chassis;
  add_chassis(chassis, k, L);

  // The centre of mass is linear in the battery's height: two layouts give the line, and
  // the battery goes where it meets the look's COM height, but never lower than resting
  // on posts just clear of the tallest board.
  const float lowest = L.pcb_top_z + kTallestOnPcb + kClearance + 2 * kDeckHalfThick + kBatteryHalf[2];
  auto layout_at = [&](float battery_z) {
    std::vector<RobotPart> parts = chassis;
    add_upper(parts, L, battery_z);
    return parts;
  };
  const double c0 = com_height_mm(layout_at(lowest)), c1 = com_height_mm(layout_at(lowest + 100));
  const double wanted = lowest + 100 * (k.com_height_mm - c0) / (c1 - c0);
  RobotShape m;
  m.parts = layout_at(static_cast<float>(std::max<double>(lowest, wanted)));
  m.com_height_mm = com_height_mm(m.parts);
  m.com_reached = wanted >= lowest;
  m.wheel_radius_mm = k.wheel_radius_mm;
  m.wheel_half_width_mm = kWheelHalfWidth;
  m.wheel_y_mm = {k.track_width_mm / 2, -k.track_width_mm / 2};
  for (const RobotPart& p : m.parts)
    m.top_mm = std::max(m.top_mm, static_cast<double>(p.centre_mm.z() + p.half_mm.z()));
  return m;
}

}  // namespace magnav::render
