// A recorded HAL stream: everything the firmware read from its hardware in one run, in the
// order it read it, and when each task ticked; made by the simulator (`magnav simulate
// --record-hal`), replayed here on the host or on a microcontroller. 32-bit words,
// little-endian, one record after another:
//   kParams  n  <n words: the FirmwareParams as the firmware was initialised with them>
//   kBalanceTick / kNavigationTick  t_lo t_hi     (the now_us() the tick saw)
//   kImu     status ax ay az gx gy gz             (int16 registers in the low halves)
//   kAdc     status n c0 .. c(n-1)
//   kDigital bits
// Replaying never allocates: the stream is read in place.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/hal.hpp"
#include "firmware/params.hpp"
#include "firmware/target/replay.hpp"

namespace magnav::fw::target {

enum StreamOp : uint32_t {
  kParams = 0x50415241,
  kBalanceTick = 1,
  kNavigationTick = 2,
  kImu = 3,
  kAdc = 4,
  kDigital = 5
};

// Runs the firmware's ticks as the stream orders them, answering its reads from the stream,
// and writes one log line per balance tick (run_replay's format). Returns the number of
// balance ticks, or -1 with a message written when the stream does not fit this firmware
// (other parameter layout, a read the stream does not have next).
int run_stream_replay(const uint32_t* words, std::size_t count, WriteText write,
                      void (*tick_cost)(int task, bool start));

}  // namespace magnav::fw::target
