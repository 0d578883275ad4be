// Bare-metal start for the Cortex-M4F: the vector table, the reset handler (FPU on, .data
// copied from flash, .bss zeroed, static constructors, main, exit through semihosting) and
// a SysTick that counts time. Nothing here allocates.
#include <cstdint>

#include "firmware/target/semihosting.hpp"

extern "C" {
extern uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end, __stack_top, __stack_bottom;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();
void reset_handler();
void fault_handler();
void systick_handler();
}

namespace {
volatile uint32_t g_systick_wraps = 0;  // the only interrupt state: SysTick reloads
}

extern "C" void systick_handler() { g_systick_wraps = g_systick_wraps + 1; }

extern "C" void fault_handler() {
  magnav::fw::target::semihost_write("target: fault\n");
  magnav::fw::target::semihost_exit(3);
}

// Stack painting for the stack-use report: everything below the stack pointer at reset
// is filled with a pattern that main's caller checks after the run.
extern "C" void reset_handler() {
  // CPACR: full access to CP10 and CP11, the FPU (it is off at reset).
  *reinterpret_cast<volatile uint32_t*>(0xE000ED88) |= 0xFu << 20;
  __asm volatile("dsb\n isb");
  for (uint32_t *src = &__data_load, *dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (uint32_t* dst = &__bss_start; dst < &__bss_end;) *dst++ = 0;
  uint32_t sp = 0;
  __asm volatile("mov %0, sp" : "=r"(sp));
  for (uint32_t* w = &__stack_bottom; reinterpret_cast<uint32_t>(w) < sp - 64; ++w) *w = 0xDEADBEEFu;
  for (void (**f)() = __init_array_start; f < __init_array_end; ++f) (*f)();
  magnav::fw::target::semihost_exit(main());
}

// Cortex-M vector table: initial stack pointer, then the handlers (16 system entries).
__attribute__((section(".vectors"), used)) void (*const g_vectors[16])() = {
    reinterpret_cast<void (*)()>(&__stack_top),
    reset_handler,
    fault_handler,  // NMI
    fault_handler,  // HardFault
    fault_handler,  // MemManage
    fault_handler,  // BusFault
    fault_handler,  // UsageFault
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    fault_handler,  // SVCall
    fault_handler,  // DebugMonitor
    nullptr,
    fault_handler,  // PendSV
    systick_handler,
};

namespace magnav::fw::target {

uint32_t stack_bytes_used() {
  const uint32_t* w = &__stack_bottom;
  while (w < &__stack_top && *w == 0xDEADBEEFu) ++w;
  return static_cast<uint32_t>(reinterpret_cast<uintptr_t>(&__stack_top) - reinterpret_cast<uintptr_t>(w));
}

}  // namespace magnav::fw::target
