# The kernel's step body is compiled once per instruction set and picked at run time
# (batch_kernel.cpp), so one portable x86-64 binary uses AVX-512 or AVX2 where the CPU has them.
# Each ISA has three files (kernel/kernel_entries.inc): kernel_<isa>.cpp (the ideal feed),
# kernel_measured_<isa>.cpp and kernel_measured_single_<isa>.cpp (the measured feeds in double and
# in float); every *_<isa>.cpp gets that ISA's flags.
# The measured files first: they are the longest compiles of the build, and make compiles a
# target's files in this order, so that the short ones fill the end of a parallel build instead of
# one long file running alone on one core (engine/CMakeLists.txt adds kernel/ first).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB measured_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kernel_measured_*.cpp)
file(GLOB body_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kernel_*.cpp)
list(REMOVE_ITEM body_sources ${CMAKE_CURRENT_SOURCE_DIR}/kernel_config.cpp)
list(REMOVE_ITEM sources ${measured_sources})
target_sources(platoon_core PRIVATE ${measured_sources} ${sources})
file(GLOB avx2_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_avx2.cpp)
file(GLOB avx512_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_avx512.cpp)
set_source_files_properties(${avx2_sources} TARGET_DIRECTORY platoon_core
  PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
set_source_files_properties(${avx512_sources} TARGET_DIRECTORY platoon_core
  PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512vl;-mavx512bw;-mavx2;-mfma;-mprefer-vector-width=512")
# The radar noise's Box-Muller takes a square root in its lane loop: without errno (its argument is
# never negative) it vectorises; IEEE sqrt is correctly rounded, so no bit changes.
set_property(SOURCE ${body_sources} TARGET_DIRECTORY platoon_core APPEND PROPERTY COMPILE_OPTIONS "-fno-math-errno")
