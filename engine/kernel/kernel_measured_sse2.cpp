// The kernel's measured entries for sse2 (kernel/kernel_entries.inc; flags in
// kernel/CMakeLists.txt).
#define PLATOON_KERNEL_NS isa_sse2_measured
#define PLATOON_KERNEL_VECTOR_BYTES 16
#define PLATOON_KERNEL_ISA sse2
#define PLATOON_KERNEL_PART measured
#include "kernel/kernel_entries.inc"
