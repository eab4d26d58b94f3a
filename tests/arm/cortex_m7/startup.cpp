// Bare-metal start-up of the Cortex-M7 firmware (qemu's mps2-an500 board; memory map in
// mps2_an500.ld) and the platform of main.cpp (firmware.hpp): vector table, reset handler (FPU
// on, .data copied, .bss zeroed, semihosting handles, constructors, main, exit), the heap monitor
// (malloc & co. and _sbrk wrapped with -Wl,--wrap) and the stack monitor (painting).
//
// Linked with newlib-nano and librdimon (semihosting: printf reaches qemu's stdout, exit() its
// exit status), -nostartfiles: this file replaces rdimon-crt0, whose SYS_HEAPINFO stack set-up
// depends on the emulator's idea of the RAM.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "firmware.hpp"

extern "C" {

// Linker script symbols.
extern std::uint32_t __stack_top;
extern std::uint32_t __stack_limit;
extern std::uint32_t __data_load;
extern std::uint32_t __data_start__;
extern std::uint32_t __data_end__;
extern std::uint32_t __bss_start__;
extern std::uint32_t __bss_end__;

int fw_main() __asm__("main");  // main.cpp's main (C++ forbids calling ::main by name)
void initialise_monitor_handles();  // librdimon: opens :tt for stdin/stdout/stderr
void __libc_init_array();

// crti.o/crtn.o are not linked (-nostartfiles); newlib's __libc_init_array calls _init().
void _init() {}
void _fini() {}
void* __dso_handle = nullptr;

// ------------------------------------------------------------------------------------------
// Faults: stop qemu with a failure (semihosting SYS_EXIT, ADP_Stopped_RunTimeErrorUnknown)
// rather than spin, so that a crash fails the test instead of hanging it.
__attribute__((naked, noreturn)) void fw_fault_handler() {
  asm volatile(
      "movs r0, #0x18\n"       // SYS_EXIT
      "ldr r1, =0x20023\n"     // ADP_Stopped_RunTimeErrorUnknown
      "bkpt 0xab\n"
      "1: b 1b\n");
}

[[noreturn]] void fw_start();

// The FPU (CP10, CP11) must be on before the first floating-point instruction, and C++ code may
// use FP registers anywhere (copies, spills): enable it here, in assembly, first thing.
__attribute__((naked, noreturn)) void Reset_Handler() {
  asm volatile(
      "ldr r0, =0xE000ED88\n"  // SCB->CPACR
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"  // CP10, CP11: full access
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "b fw_start\n");
}

[[noreturn]] void fw_start() {
  for (std::uint32_t *src = &__data_load, *dst = &__data_start__; dst < &__data_end__;)
    *dst++ = *src++;
  for (std::uint32_t* dst = &__bss_start__; dst < &__bss_end__;) *dst++ = 0;
  initialise_monitor_handles();
  __libc_init_array();
  std::exit(fw_main());
}

// The vector table at 0x0 (VTOR's reset value): initial SP, reset, the ten system exceptions.
using Handler = void (*)();
__attribute__((section(".isr_vector"), used)) const Handler fw_vector_table[16] = {
    reinterpret_cast<Handler>(&__stack_top),
    Reset_Handler,
    fw_fault_handler,  // NMI
    fw_fault_handler,  // HardFault
    fw_fault_handler,  // MemManage
    fw_fault_handler,  // BusFault
    fw_fault_handler,  // UsageFault (e.g. an FP instruction with the FPU off)
    nullptr, nullptr, nullptr, nullptr,
    fw_fault_handler,  // SVCall
    fw_fault_handler,  // DebugMonitor
    nullptr,
    fw_fault_handler,  // PendSV
    fw_fault_handler,  // SysTick
};

// ------------------------------------------------------------------------------------------
// Heap monitor. Every way into newlib's allocator is wrapped (-Wl,--wrap=malloc,...); a call
// made from inside another wrapped call (calloc -> _malloc_r) counts once. Single-threaded.
struct _reent;
void* __real_malloc(std::size_t);
void* __real__malloc_r(_reent*, std::size_t);
void* __real_calloc(std::size_t, std::size_t);
void* __real__calloc_r(_reent*, std::size_t, std::size_t);
void* __real_realloc(void*, std::size_t);
void* __real__realloc_r(_reent*, void*, std::size_t);
void* __real__sbrk(std::ptrdiff_t);
}

namespace {
int g_phase = 0;
int g_depth = 0;
long g_allocations[3] = {0, 0, 0};
long g_sbrk[3] = {0, 0, 0};
long g_sbrk_bytes = 0;

struct Counted {
  Counted() {
    if (g_depth++ == 0) ++g_allocations[g_phase];
  }
  ~Counted() { --g_depth; }
};

constexpr std::uint32_t kPaint = 0xA5A5A5A5u;
}  // namespace

extern "C" {
void* __wrap_malloc(std::size_t n) {
  Counted c;
  return __real_malloc(n);
}
void* __wrap__malloc_r(_reent* r, std::size_t n) {
  Counted c;
  return __real__malloc_r(r, n);
}
void* __wrap_calloc(std::size_t k, std::size_t n) {
  Counted c;
  return __real_calloc(k, n);
}
void* __wrap__calloc_r(_reent* r, std::size_t k, std::size_t n) {
  Counted c;
  return __real__calloc_r(r, k, n);
}
void* __wrap_realloc(void* p, std::size_t n) {
  Counted c;
  return __real_realloc(p, n);
}
void* __wrap__realloc_r(_reent* r, void* p, std::size_t n) {
  Counted c;
  return __real__realloc_r(r, p, n);
}
void* __wrap__sbrk(std::ptrdiff_t n) {
  ++g_sbrk[g_phase];
  g_sbrk_bytes += n;
  return __real__sbrk(n);
}

void fw_set_phase(int phase) { g_phase = phase; }
long fw_allocations(int phase) { return g_allocations[phase]; }
long fw_sbrk_calls(int phase) { return g_sbrk[phase]; }
long fw_heap_bytes() { return g_sbrk_bytes; }
bool fw_bare_metal() { return true; }

// No prologue: sp is the caller's.
__attribute__((naked)) const void* fw_stack_pointer() {
  asm volatile(
      "mov r0, sp\n"
      "bx lr\n");
}

// Paints from the bottom of the stack region up to a little below this function's frame.
__attribute__((noinline)) void fw_stack_paint() {
  volatile std::uint32_t* p = &__stack_limit;
  volatile std::uint32_t* const top =
      static_cast<volatile std::uint32_t*>(__builtin_frame_address(0)) - 16;
  while (p < top) *p++ = kPaint;
}

__attribute__((noinline)) std::size_t fw_stack_used(const void* sp) {
  const std::uint32_t* p = &__stack_limit;
  while (*p == kPaint) ++p;
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(sp) -
                                  reinterpret_cast<std::uintptr_t>(p));
}

__attribute__((noinline)) void fw_mark_begin() { asm volatile("" ::: "memory"); }
__attribute__((noinline)) void fw_mark_end() { asm volatile("" ::: "memory"); }
}
