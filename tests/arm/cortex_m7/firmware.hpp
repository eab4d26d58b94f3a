// What main.cpp needs from the platform: the heap monitor, the stack monitor and the markers that
// delimit the measured control steps. startup.cpp implements them on the Cortex-M7 (mps2-an500
// under qemu); host.cpp gives the same program on the build machine, for the comparison.
#pragma once

#include <cstddef>

extern "C" {

/// Allocation phases: 0 = set-up (allowed), 1 = control steps (must stay 0), 2 = after (I/O).
void fw_set_phase(int phase);
/// Calls into the heap (malloc, calloc, realloc, their _r forms) counted in `phase`.
long fw_allocations(int phase);
/// Calls of _sbrk (the heap growing) counted in `phase`.
long fw_sbrk_calls(int phase);
/// Bytes the heap has grown by (sum of _sbrk increments): the heap the program needs.
long fw_heap_bytes();

/// The caller's stack pointer (0 on the host).
const void* fw_stack_pointer();
/// Fills the unused stack below the caller's frame with a pattern...
void fw_stack_paint();
/// ... and returns how many bytes below `sp` (the caller's stack pointer, fw_stack_pointer())
/// have been written since: the deepest stack of everything it called in between. 0 on the host.
std::size_t fw_stack_used(const void* sp);

/// Empty, never inlined: the instruction count of one step is what executes between them
/// (scripts/test-cortex-m7.sh counts it in a qemu execution trace).
void fw_mark_begin();
void fw_mark_end();

/// Whether the program runs on the bare-metal target.
bool fw_bare_metal();
}
