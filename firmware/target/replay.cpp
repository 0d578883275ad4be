#include "firmware/target/replay.hpp"

namespace magnav::fw::target {

namespace {

// A triangle wave in [-amplitude, +amplitude] with the given period, integer microseconds.
int32_t triangle(uint64_t t_us, uint64_t period_us, int32_t amplitude) {
  const uint64_t phase = t_us % period_us;
  const int64_t quarter = static_cast<int64_t>(period_us / 4);
  const int64_t x = static_cast<int64_t>(phase);
  int64_t v = 0;  // in units of amplitude / quarter
  if (x < quarter) {
    v = x;
  } else if (x < 3 * quarter) {
    v = 2 * quarter - x;
  } else {
    v = x - 4 * quarter;
  }
  return static_cast<int32_t>(v * amplitude / quarter);
}

constexpr uint64_t kHoldUs = 1000000;

char hex_digit(uint32_t v) { return static_cast<char>(v < 10 ? '0' + v : 'a' + v - 10); }

char* put_hex(char* p, uint32_t v) {
  for (int shift = 28; shift >= 0; shift -= 4) *p++ = hex_digit((v >> shift) & 0xF);
  return p;
}

char* put_uint(char* p, uint64_t v) {
  char digits[24];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  while (n > 0) *p++ = digits[--n];
  return p;
}

uint32_t bits_of(float f) {
  uint32_t u = 0;
  __builtin_memcpy(&u, &f, sizeof u);
  return u;
}

}  // namespace

HalStatus ReplayHal::read_imu(ImuRaw& out) {
  // Pitch in millidegrees: upright while held, then the triangle wave.
  const int32_t mdeg = now_ < kHoldUs ? 0 : triangle(now_ - kHoldUs, 2000000, 1500);
  // Small-angle registers at the MPU6050's +-2 g / +-250 dps scales (16384 LSB/g, 131
  // LSB/dps): ax = g sin(pitch) ~ 16384 * pitch_rad, az = 1 g, gy = the wave's slope
  // (1.5 deg per 0.5 s = 3 dps, sign by the wave's half).
  const int64_t ax = static_cast<int64_t>(mdeg) * 16384 * 31416 / (180 * 1000 * 10000);
  out.ax = static_cast<int16_t>(ax * static_cast<int64_t>(p_.imu.axis_sign));
  out.ay = 0;
  out.az = 16384;
  const int32_t rising = now_ < kHoldUs                                                                       ? 0
                         : (((now_ - kHoldUs) % 2000000) < 500000 || ((now_ - kHoldUs) % 2000000) >= 1500000) ? 1
                                                                                                              : -1;
  out.gx = 0;
  out.gy = static_cast<int16_t>(rising * 393);  // 3 dps
  out.gz = 0;
  return HalStatus::ok;
}

HalStatus ReplayHal::read_adc(uint16_t* counts, int count) {
  // The line's offset in 0.01 mm, then a tent-shaped field over each channel's position
  // (channels 10 mm apart): counts rise from the null (2048) toward 3000 over the line.
  const int32_t offset = now_ < kHoldUs ? 0 : triangle(now_ - kHoldUs, 5000000, 1200);
  for (int i = 0; i < count; ++i) {
    const int32_t position = (i - count / 2) * 1000;  // 0.01 mm
    int32_t d = position - offset;
    if (d < 0) d = -d;
    const int32_t lift = d >= 2500 ? 0 : (2500 - d) * 952 / 2500;
    counts[i] = static_cast<uint16_t>(2048 + lift);
  }
  return HalStatus::ok;
}

void write_log_line(uint64_t t_us, float rate_left, float rate_right, const TelemetryRecord& r, bool enabled,
                    WriteText write) {
  char line[128];
  char* p = put_uint(line, t_us);
  for (float f : {rate_left, rate_right, r.steer_mm_s, r.pitch_deg, r.e_est_mm}) {
    *p++ = ' ';
    p = put_hex(p, bits_of(f));
  }
  *p++ = ' ';
  *p++ = enabled ? '1' : '0';
  *p++ = '\n';
  *p = '\0';
  write(line);
}

bool init_or_report(RobotFirmware& firmware, const FirmwareParams& params, Hal& hal, const char* what,
                    WriteText write) {
  char why[160];
  if (firmware.init(params, hal, why, sizeof why)) return true;
  write(what);
  write(": ");
  write(why);
  write("\n");
  return false;
}

int run_replay(double seconds, WriteText write, void (*tick_cost)(int task, bool start)) {
  static FirmwareParams params;  // defaults: the paper robot, Hall navigation
  static ReplayHal hal(params);
  static RobotFirmware firmware;
  if (!init_or_report(firmware, params, hal, "firmware rejected its parameters", write)) return -1;
  const uint64_t end_us = static_cast<uint64_t>(seconds * 1e6);
  const uint64_t balance_us = firmware.balance().period_us(), nav_us = firmware.navigation().period_us();
  int ticks = 0;
  for (uint64_t t = 0; t < end_us; t += balance_us) {
    // Navigation first when both are due: its command reaches this balance tick.
    if (t % nav_us == 0) {
      hal.set_time_us(t);
      timed_tick(tick_cost, 1, [&] { firmware.navigation_tick(); });
    }
    hal.set_time_us(t);
    timed_tick(tick_cost, 0, [&] { firmware.balance_tick(); });
    write_log_line(t, hal.rate(kLeft), hal.rate(kRight), hal.last_record(), hal.enabled(), write);
    ++ticks;
  }
  return ticks;
}

}  // namespace magnav::fw::target
