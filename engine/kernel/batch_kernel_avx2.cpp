// The batch kernel's step loop for avx2 (compile flags in kernel/CMakeLists.txt).
#define PLATOON_KERNEL_NS isa_avx2
#define PLATOON_KERNEL_ENTRY step_loop_avx2
#define PLATOON_KERNEL_VECTOR_BYTES 32
#include "kernel/batch_steps.inc"
