#include "sim/hal_recording.hpp"

#include <cstring>

#include "core/atomic_file.hpp"
#include "firmware/target/hal_stream.hpp"

namespace magnav::sim {

using namespace fw::target;

void HalRecording::params(const fw::FirmwareParams& p) {
  static_assert(sizeof(fw::FirmwareParams) % 4 == 0, "the parameters travel as 32-bit words");
  words_.push_back(kParams);
  words_.push_back(sizeof p / 4);
  const std::size_t at = words_.size();
  words_.resize(at + sizeof p / 4);
  std::memcpy(&words_[at], &p, sizeof p);
}

void HalRecording::tick(bool navigation, uint64_t now_us) {
  words_.insert(words_.end(), {navigation ? kNavigationTick : kBalanceTick, static_cast<uint32_t>(now_us),
                               static_cast<uint32_t>(now_us >> 32)});
}

void HalRecording::imu(fw::HalStatus status, const fw::ImuRaw& r) {
  words_.push_back(kImu);
  words_.push_back(status == fw::HalStatus::ok ? 0 : 1);
  for (int16_t v : {r.ax, r.ay, r.az, r.gx, r.gy, r.gz}) words_.push_back(static_cast<uint16_t>(v));
}

void HalRecording::adc(fw::HalStatus status, const uint16_t* counts, int count) {
  words_.push_back(kAdc);
  words_.push_back(status == fw::HalStatus::ok ? 0 : 1);
  words_.push_back(static_cast<uint32_t>(count));
  for (int i = 0; i < count; ++i) words_.push_back(counts[i]);
}

void HalRecording::digital(uint32_t bits) {
  words_.push_back(kDigital);
  words_.push_back(bits);
}

void HalRecording::write_file(const std::string& path) const {
  // The host is little-endian (x86-64, AArch64), as the Cortex-M reading the file is.
  std::string bytes(words_.size() * 4, '\0');
  std::memcpy(bytes.data(), words_.data(), bytes.size());
  write_file_atomically(path, bytes);
}

}  // namespace magnav::sim
