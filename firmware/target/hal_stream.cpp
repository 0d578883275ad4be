#include "firmware/target/hal_stream.hpp"

#include "firmware/tasks.hpp"

namespace magnav::fw::target {

namespace {

// The firmware's hardware, answered from the stream; the commands kept for the log.
class StreamHal : public CommandKeepingHal {
 public:
  StreamHal(const uint32_t* words, std::size_t count) : w_(words), n_(count) {}
  bool ok() const { return ok_; }
  const char* error() const { return error_; }
  bool at_end() const { return pos_ >= n_; }
  uint32_t peek() const { return pos_ < n_ ? w_[pos_] : 0; }
  uint32_t take() { return pos_ < n_ ? w_[pos_++] : (fail("the stream ends early"), 0u); }
  void fail(const char* why) {
    if (ok_) error_ = why;
    ok_ = false;
  }
  HalStatus read_imu(ImuRaw& out) override {
    if (take() != kImu) {
      fail("the firmware read the IMU where the stream has another read");
      return HalStatus::error;
    }
    const HalStatus status = take() == 0 ? HalStatus::ok : HalStatus::error;
    int16_t* regs[6] = {&out.ax, &out.ay, &out.az, &out.gx, &out.gy, &out.gz};
    for (int16_t* r : regs) *r = static_cast<int16_t>(take() & 0xFFFFu);
    return status;
  }
  HalStatus read_adc(uint16_t* counts, int count) override {
    if (take() != kAdc) {
      fail("the firmware read the ADC where the stream has another read");
      return HalStatus::error;
    }
    const HalStatus status = take() == 0 ? HalStatus::ok : HalStatus::error;
    const uint32_t n = take();
    for (uint32_t i = 0; i < n; ++i) {
      const uint16_t c = static_cast<uint16_t>(take());
      if (static_cast<int>(i) < count) counts[i] = c;
    }
    if (static_cast<int>(n) != count) fail("the stream's ADC read has another channel count");
    return status;
  }
  uint32_t read_digital() override {
    if (take() != kDigital) {
      fail("the firmware read the digital inputs where the stream has another read");
      return 0;
    }
    return take();
  }

 private:
  const uint32_t* w_;
  std::size_t n_, pos_ = 0;
  bool ok_ = true;
  const char* error_ = "";
};

}  // namespace

int run_stream_replay(const uint32_t* words, std::size_t count, WriteText write,
                      void (*tick_cost)(int task, bool start)) {
  StreamHal hal(words, count);
  FirmwareParams params;
  RobotFirmware firmware;
  if (hal.take() != kParams || hal.take() != sizeof(FirmwareParams) / 4) {
    write("the stream's parameters are not this firmware's FirmwareParams (another layout or version)\n");
    return -1;
  }
  uint32_t* dst = reinterpret_cast<uint32_t*>(&params);
  for (std::size_t i = 0; i < sizeof(FirmwareParams) / 4; ++i) dst[i] = hal.take();
  if (!init_or_report(firmware, params, hal, "firmware rejected the stream's parameters", write)) return -1;
  int ticks = 0;
  while (hal.ok() && !hal.at_end()) {
    const uint32_t op = hal.take();
    const uint64_t t_lo = hal.take(), t = t_lo | static_cast<uint64_t>(hal.take()) << 32;
    hal.set_time_us(t);
    if (op == kNavigationTick) {
      timed_tick(tick_cost, 1, [&] { firmware.navigation_tick(); });
      continue;
    }
    if (op != kBalanceTick) {
      hal.fail("a tick was expected");
      break;
    }
    timed_tick(tick_cost, 0, [&] { firmware.balance_tick(); });
    const TelemetryRecord& r = hal.last_record();
    write_log_line(t, hal.rate(kLeft), hal.rate(kRight), r, hal.enabled(), write);
    ++ticks;
  }
  if (!hal.ok()) {
    write("stream out of step: ");
    write(hal.error());
    write("\n");
    return -1;
  }
  return ticks;
}

}  // namespace magnav::fw::target
