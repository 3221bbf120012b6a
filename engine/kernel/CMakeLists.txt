# The batch kernel is compiled once per instruction set and picked at run time (batch_kernel.cpp),
# so one portable x86-64 binary uses AVX-512 or AVX2 where the CPU has them.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(platoon_core PRIVATE ${sources})
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/batch_kernel_avx2.cpp TARGET_DIRECTORY platoon_core
  PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/batch_kernel_avx512.cpp TARGET_DIRECTORY platoon_core
  PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512vl;-mavx512bw;-mavx2;-mfma;-mprefer-vector-width=512")
