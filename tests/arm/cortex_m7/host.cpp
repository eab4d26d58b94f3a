// The platform of main.cpp on the build machine (scripts/test-cortex-m7.sh builds main.cpp +
// host.cpp with the host compiler, to compare the numbers): no heap or stack monitoring here;
// tests/no_alloc/no_alloc_core.cpp is the host's allocation proof.
#include "firmware.hpp"

extern "C" {
void fw_set_phase(int) {}
long fw_allocations(int) { return 0; }
long fw_sbrk_calls(int) { return 0; }
long fw_heap_bytes() { return 0; }
const void* fw_stack_pointer() { return nullptr; }
void fw_stack_paint() {}
std::size_t fw_stack_used(const void*) { return 0; }
void fw_mark_begin() {}
void fw_mark_end() {}
bool fw_bare_metal() { return false; }
}
