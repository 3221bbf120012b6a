# libFuzzer targets (issue 4), built when PLATOON_FUZZ is ON with clang (scripts/ci_fuzz.sh):
#   fuzz_experiment - the experiment JSON parser and validation (io/experiment_json.h, model/validate.h)
#   fuzz_sweep      - the sweep file reader and planner (sweep/spec/sweep_spec.h, sweep/plan/sweep_plan.h)
#   fuzz_result     - the result-document reader that trusts job files again (io/result_json.h)
# Seed corpora: fuzz/corpus/<target>/. The engine libraries get coverage instrumentation
# (fuzzer-no-link) and the same sanitizers as the targets, so a report inside them is caught.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PLATOON_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14")
endif()

set(platoon_fuzz_sanitizers address,undefined)
set(platoon_fuzz_common -fno-omit-frame-pointer -fno-sanitize-recover=all -g1)
foreach(lib platoon_core platoon_io platoon_sweep)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,${platoon_fuzz_sanitizers}
                         ${platoon_fuzz_common})
endforeach()
# No fuzzer reaches the kernel's per-ISA files (they parse, check and plan; no sample is drawn),
# and instrumented they were about 80 % of this build: the largest per-ISA file (then
# informed_kernel_avx2.cpp) alone took 399 s of CPU with coverage, ASan and UBSan at -O2, 56 s
# plain at -O1 (issue 36, CI within 45 minutes). They are compiled plain at -O0; every other file
# keeps the instrumentation.
file(GLOB platoon_fuzz_isa_sources ${PROJECT_SOURCE_DIR}/engine/kernel/*_sse2.cpp
     ${PROJECT_SOURCE_DIR}/engine/kernel/*_avx2.cpp ${PROJECT_SOURCE_DIR}/engine/kernel/*_avx512.cpp)
set_property(SOURCE ${platoon_fuzz_isa_sources} TARGET_DIRECTORY platoon_core APPEND
             PROPERTY COMPILE_OPTIONS "-fno-sanitize=all;-O0")
# The command links the instrumented libraries, so it needs the sanitizer runtimes too.
target_link_options(platoon PRIVATE -fsanitize=${platoon_fuzz_sanitizers})

foreach(name experiment sweep result)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzzer.cpp)
  target_link_libraries(fuzz_${name} PRIVATE platoon::sweep platoon_warnings)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${platoon_fuzz_sanitizers}
                         ${platoon_fuzz_common})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${platoon_fuzz_sanitizers})
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
