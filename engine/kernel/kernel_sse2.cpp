// The kernel's ideal entries for sse2 (kernel/kernel_entries.inc; flags in
// kernel/CMakeLists.txt).
#define PLATOON_KERNEL_NS isa_sse2_ideal
#define PLATOON_KERNEL_VECTOR_BYTES 16
#define PLATOON_KERNEL_ISA sse2
#define PLATOON_KERNEL_PART ideal
#include "kernel/kernel_entries.inc"
