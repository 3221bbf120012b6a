// The kernel's measured single entries for avx512 (kernel/kernel_entries.inc; flags in
// kernel/CMakeLists.txt).
#define PLATOON_KERNEL_NS isa_avx512_measured_single
#define PLATOON_KERNEL_VECTOR_BYTES 64
#define PLATOON_KERNEL_ISA avx512
#define PLATOON_KERNEL_PART measured_single
#include "kernel/kernel_entries.inc"
