#include "firmware/target/semihosting.hpp"

namespace magnav::fw::target {

namespace {

constexpr uint32_t kSysWrite0 = 0x04, kSysExitExtended = 0x20;
constexpr uint32_t kApplicationExit = 0x20026;  // ADP_Stopped_ApplicationExit

uint32_t semihost_call(uint32_t op, const void* arg) {
  register uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void semihost_write(const char* text) { semihost_call(kSysWrite0, text); }

void semihost_exit(int status) {
  // SYS_EXIT_EXTENDED carries the status to QEMU's exit code.
  const uint32_t block[2] = {kApplicationExit, static_cast<uint32_t>(status)};
  semihost_call(kSysExitExtended, block);
  for (;;) {
  }
}

}  // namespace magnav::fw::target
