// What the firmware read from the simulated hardware in one run, in order, and when each
// task ticked: the stream firmware/target/hal_stream.hpp replays on a microcontroller (or
// on the host) to check that the firmware computes the same thing there.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/hal.hpp"
#include "firmware/params.hpp"

namespace magnav::sim {

class HalRecording {
 public:
  void params(const fw::FirmwareParams& p);
  void tick(bool navigation, uint64_t now_us);
  void imu(fw::HalStatus status, const fw::ImuRaw& raw);
  void adc(fw::HalStatus status, const uint16_t* counts, int count);
  void digital(uint32_t bits);
  const std::vector<uint32_t>& words() const { return words_; }
  // Little-endian 32-bit words; atomic.
  void write_file(const std::string& path) const;

 private:
  std::vector<uint32_t> words_;
};

}  // namespace magnav::sim
