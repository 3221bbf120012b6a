// The batch kernel's step loops, double and single precision, for avx2 (compile flags in
// kernel/CMakeLists.txt).
#define PLATOON_KERNEL_NS isa_avx2
#define PLATOON_KERNEL_ENTRY step_loop_avx2
#define PLATOON_KERNEL_SINGLE_ENTRY step_loop_single_avx2
#define PLATOON_KERNEL_VECTOR_BYTES 32
#include "kernel/batch_steps.inc"
#include "kernel/batch_steps_single.inc"
