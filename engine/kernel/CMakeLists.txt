# The batch kernel is compiled once per instruction set and picked at run time (batch_kernel.cpp),
# so one portable x86-64 binary uses AVX-512 or AVX2 where the CPU has them. Every *_<isa>.cpp
# (the fast path's batch_kernel_<isa>.cpp, the informed path's informed_kernel_<isa>.cpp) gets
# that ISA's flags.
# The informed files first: they are the longest compiles of the build (about 40 s each), and make
# compiles a target's files in this order, so that the short ones fill the end of a parallel build
# instead of one informed file running alone on one core (engine/CMakeLists.txt adds kernel/ first).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB informed_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/informed_kernel_*.cpp)
list(REMOVE_ITEM sources ${informed_sources})
target_sources(platoon_core PRIVATE ${informed_sources} ${sources})
file(GLOB avx2_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_avx2.cpp)
file(GLOB avx512_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_avx512.cpp)
set_source_files_properties(${avx2_sources} TARGET_DIRECTORY platoon_core
  PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
set_source_files_properties(${avx512_sources} TARGET_DIRECTORY platoon_core
  PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512vl;-mavx512bw;-mavx2;-mfma;-mprefer-vector-width=512")
# The informed path's Box-Muller takes a square root inside its lane loops: without errno (its
# argument is never negative) it vectorises; IEEE sqrt is correctly rounded, so no bit changes.
set_property(SOURCE ${informed_sources} TARGET_DIRECTORY platoon_core APPEND PROPERTY COMPILE_OPTIONS "-fno-math-errno")
