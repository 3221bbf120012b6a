// The kernel's measured single entries for avx2 (kernel/kernel_entries.inc; flags in
// kernel/CMakeLists.txt).
#define PLATOON_KERNEL_NS isa_avx2_measured_single
#define PLATOON_KERNEL_VECTOR_BYTES 32
#define PLATOON_KERNEL_ISA avx2
#define PLATOON_KERNEL_PART measured_single
#include "kernel/kernel_entries.inc"
