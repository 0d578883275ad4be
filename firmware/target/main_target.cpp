// The firmware on the Cortex-M4F under QEMU: the replay's log on the semihosting console,
// then the cost of each task's tick (SysTick counts under -icount: see target-check.sh)
// and the stack the run used.
#include <cstddef>
#include <cstdint>

#include "firmware/target/hal_stream.hpp"
#include "firmware/target/replay.hpp"
#include "firmware/target/semihosting.hpp"

#ifdef MAGNAV_REPLAY_STREAM
extern "C" const char _binary_hal_stream_bin_start[], _binary_hal_stream_bin_end[];
#endif

namespace {

using magnav::fw::target::semihost_write;

volatile uint32_t* const kSysTick = reinterpret_cast<volatile uint32_t*>(0xE000E010);  // CTRL, LOAD, VAL

struct Cost {
  uint32_t start = 0, max = 0;
  uint64_t sum = 0;
  uint32_t n = 0;
};
Cost g_cost[2];

void tick_cost(int task, bool start) {
  const uint32_t now = kSysTick[2];  // counts down
  Cost& c = g_cost[task];
  if (start) {
    c.start = now;
    return;
  }
  const uint32_t used = (c.start - now) & 0xFFFFFFu;
  if (used > c.max) c.max = used;
  c.sum += used;
  ++c.n;
}

void write_uint(uint64_t v) {
  char digits[24], out[24];
  int n = 0, k = 0;
  do {
    digits[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  while (n > 0) out[k++] = digits[--n];
  out[k] = '\0';
  semihost_write(out);
}

}  // namespace

int main() {
  kSysTick[1] = 0xFFFFFFu;  // LOAD: the longest period; a tick takes far less
  kSysTick[2] = 0;
  kSysTick[0] = 0x7u;  // processor clock, interrupt on wrap, enabled
#ifdef MAGNAV_REPLAY_STREAM
  // The recorded stream, linked in by objcopy (CMakeLists.txt), 4-byte aligned.
  const auto* words = reinterpret_cast<const uint32_t*>(_binary_hal_stream_bin_start);
  const std::size_t count = static_cast<std::size_t>(_binary_hal_stream_bin_end - _binary_hal_stream_bin_start) / 4;
  const int ticks = magnav::fw::target::run_stream_replay(words, count, semihost_write, tick_cost);
#else
  const int ticks = magnav::fw::target::run_replay(MAGNAV_REPLAY_SECONDS, semihost_write, tick_cost);
#endif
  if (ticks < 0) return 1;
  const char* names[2] = {"balance", "navigation"};
  for (int t = 0; t < 2; ++t) {
    semihost_write("# cost ");
    semihost_write(names[t]);
    semihost_write(" ticks ");
    write_uint(g_cost[t].n);
    semihost_write(" systick_max ");
    write_uint(g_cost[t].max);
    semihost_write(" systick_mean ");
    write_uint(g_cost[t].n ? g_cost[t].sum / g_cost[t].n : 0);
    semihost_write("\n");
  }
  semihost_write("# stack_bytes ");
  write_uint(magnav::fw::target::stack_bytes_used());
  semihost_write("\n");
  return 0;
}

// The firmware's Hal has a virtual destructor, whose deleting variant names operator
// delete; nothing deletes (no heap), so it only has to exist.
void operator delete(void*) noexcept { magnav::fw::target::semihost_exit(4); }
void operator delete(void*, unsigned) noexcept { magnav::fw::target::semihost_exit(4); }
