// The firmware must not touch the heap after initialisation. This binary replaces the
// global operator new to count allocations while both tasks run a thousand ticks.
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "firmware/tasks.hpp"
#include "tests/support/fake_hal.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// GCC cannot see that these pair with the malloc above.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

int main() {
  using namespace magnav;
  test::FakeHal hal;
  hal.keep_records = false;
  fw::FirmwareParams params;
  fw::RobotFirmware firmware;
  char why[160];
  if (!firmware.init(params, hal, why, sizeof why)) {
    std::fprintf(stderr, "init failed: %s\n", why);
    return 1;
  }
  hal.set_pitch(0.5, 0.0, 1.0);
  hal.adc[2] = 2400;
  g_counting = true;
  for (int i = 0; i < 1000; ++i) {
    if (i % 4 == 0) firmware.navigation_tick();
    firmware.balance_tick();
    hal.t_us += 5000;
  }
  g_counting = false;
  // Prove the counter works: this allocation must be seen.
  g_counting = true;
  int* probe = new int(1);
  g_counting = false;
  delete probe;
  long during = g_allocations.load() - 1;
  std::printf("heap allocations during 1000 ticks: %ld\n", during);
  if (g_allocations.load() < 1) {
    std::printf("0 passed, 1 failed: the allocation counter saw nothing\n");
    return 1;
  }
  std::printf("%s\n", during == 0 ? "1 passed, 0 failed" : "0 passed, 1 failed");
  return during == 0 ? 0 : 1;
}
