// The batch kernel's step loop for avx512 (compile flags in kernel/CMakeLists.txt).
#define PLATOON_KERNEL_NS isa_avx512
#define PLATOON_KERNEL_ENTRY step_loop_avx512
#define PLATOON_KERNEL_VECTOR_BYTES 64
#include "kernel/batch_steps.inc"
