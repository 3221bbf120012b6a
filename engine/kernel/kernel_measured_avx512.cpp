// The kernel's measured entries for avx512 (kernel/kernel_entries.inc; flags in
// kernel/CMakeLists.txt).
#define PLATOON_KERNEL_NS isa_avx512_measured
#define PLATOON_KERNEL_VECTOR_BYTES 64
#define PLATOON_KERNEL_ISA avx512
#define PLATOON_KERNEL_PART measured
#include "kernel/kernel_entries.inc"
