// The batch kernel's step loop for avx2 (compile flags in kernel/CMakeLists.txt).
#define PLATOON_KERNEL_NS isa_avx2
#define PLATOON_KERNEL_ENTRY step_loop_avx2
#include "kernel/batch_steps.inc"
