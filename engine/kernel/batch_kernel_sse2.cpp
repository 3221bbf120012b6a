// The batch kernel's step loops, double and single precision, for sse2 (compile flags in
// kernel/CMakeLists.txt).
#define PLATOON_KERNEL_NS isa_sse2
#define PLATOON_KERNEL_ENTRY step_loop_sse2
#define PLATOON_KERNEL_SINGLE_ENTRY step_loop_single_sse2
#define PLATOON_KERNEL_VECTOR_BYTES 16
#include "kernel/batch_steps.inc"
#include "kernel/batch_steps_single.inc"
