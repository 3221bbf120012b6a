// The kernel's ideal entries for avx2 (kernel/kernel_entries.inc; flags in
// kernel/CMakeLists.txt).
#define PLATOON_KERNEL_NS isa_avx2_ideal
#define PLATOON_KERNEL_VECTOR_BYTES 32
#define PLATOON_KERNEL_ISA avx2
#define PLATOON_KERNEL_PART ideal
#include "kernel/kernel_entries.inc"
