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
set(platoon_fuzz_common -fno-omit-frame-pointer -fno-sanitize-recover=all -g)
foreach(lib platoon_core platoon_io platoon_sweep)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,${platoon_fuzz_sanitizers}
                         ${platoon_fuzz_common})
endforeach()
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
