// Arm semihosting (bkpt 0xAB): the target's console and exit under QEMU
// (-semihosting-config enable=on). Two calls only: write a string, exit with a status.
#pragma once

#include <cstdint>

namespace magnav::fw::target {

void semihost_write(const char* text);
[[noreturn]] void semihost_exit(int status);
// Bytes of the painted stack the run has touched (startup.cpp).
uint32_t stack_bytes_used();

}  // namespace magnav::fw::target
