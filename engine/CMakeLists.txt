# Three static libraries, one per layer, so that JSON never reaches the core:
#   platoon::core  - core/ model/ kernel/ stats/ stability/ (the model and the kernel; no JSON)
#   platoon::io    - io/ (JSON adapters, CSV, provenance)
#   platoon::sweep - sweep/ (spec, plan, cache, run, mpi, output) and studies/ (the paper's studies)
# and the thin `platoon` command in cli/.
add_library(platoon_core STATIC)
add_library(platoon::core ALIAS platoon_core)
target_include_directories(platoon_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(platoon_core
  PUBLIC OpenMP::OpenMP_CXX Random123::Random123 fmt::fmt platoon_fp
  PRIVATE platoon_warnings)

# Build-time version stamp (git commit), regenerated on every build, rewritten only on change. It
# is a library of its own so that the core has no generated source: a library that has one keeps
# every target that links it waiting for it (see OPTIMIZE_DEPENDENCIES below).
set(version_cpp ${CMAKE_CURRENT_BINARY_DIR}/version_info.cpp)
add_custom_target(platoon_version_stamp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${version_cpp}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/GitVersion.cmake
  BYPRODUCTS ${version_cpp}
  COMMENT "Stamping the git commit")
add_library(platoon_version STATIC ${version_cpp})
target_include_directories(platoon_version PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(platoon_version platoon_version_stamp)
target_link_libraries(platoon_core PUBLIC platoon_version)

foreach(dir kernel core model stats stability)  # kernel/ first: see kernel/CMakeLists.txt
  add_subdirectory(${dir})
endforeach()

add_library(platoon_io STATIC)
add_library(platoon::io ALIAS platoon_io)
target_link_libraries(platoon_io PUBLIC platoon::core nlohmann_json::nlohmann_json spdlog::spdlog
                      PRIVATE platoon_warnings)
add_subdirectory(io)

add_library(platoon_sweep STATIC)
add_library(platoon::sweep ALIAS platoon_sweep)
target_link_libraries(platoon_sweep PUBLIC platoon::io PRIVATE platoon_warnings)
if(PLATOON_HAVE_MPI)
  target_link_libraries(platoon_sweep PUBLIC MPI::MPI_CXX)
  target_compile_definitions(platoon_sweep PUBLIC PLATOON_HAVE_MPI=1)
endif()
add_subdirectory(sweep)
add_subdirectory(studies)

# Precompiled headers (issue 18's build time): nlohmann-json, spdlog and fmt (and CLI11 for cli/)
# compiled once per library instead of in every file of io/, sweep/ and cli/; the core (no JSON)
# has none. Measured once (docs/BENCHMARKS.md, 2026-12-21): 10 % less compile CPU for the binary,
# not the 3-minute goal, and not yet through every CI stage, so off by default: -DPLATOON_PCH=ON.
option(PLATOON_PCH "Precompile the third-party headers of the io, sweep and cli targets" OFF)
set(platoon_pch_headers <nlohmann/json.hpp> <spdlog/spdlog.h> <fmt/format.h>)
if(PLATOON_PCH)
  target_precompile_headers(platoon_io PRIVATE ${platoon_pch_headers})
  target_precompile_headers(platoon_sweep PRIVATE ${platoon_pch_headers})
endif()

add_subdirectory(cli)
if(PLATOON_HAVE_PYTHON)
  add_subdirectory(python)
endif()

# Static and object libraries link nothing, so they need not wait for the libraries they use: with
# OPTIMIZE_DEPENDENCIES the files of io, sweep and cli compile beside the core's (only the binary's
# link waits for all). Without it make builds the layers one after the other, and each layer's
# last file (the io batch, the second cli batch) ran with one core idle: the first build used 152 %
# of two cores, 189 % with this (docs/BENCHMARKS.md, 2026-12-21 (night)).
set_target_properties(platoon_core platoon_io platoon_sweep platoon_cli PROPERTIES
                      OPTIMIZE_DEPENDENCIES ON)

# io, sweep and the command are not hot (the kernel and the sample loops are in the core, and they
# have no OpenMP): -O2 instead of Release's -O3 compiles them with 12 % less CPU. No bit changes:
# neither level makes a value-changing optimisation (platoon_fp).
foreach(target platoon_io platoon_sweep platoon_cli)
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O2>)
endforeach()

# Unity builds (issue 18's build time): the io, sweep and cli files compiled in batches of 16, so
# that the standard library, nlohmann-json, spdlog, fmt and CLI11 are parsed once per batch instead
# of once per file: 2.3x less compile CPU for the binary (docs/BENCHMARKS.md, 2026-12-21). The
# core stays file by file: its time is the kernel's per-ISA files, which a batch cannot share
# (measured: no gain). -DPLATOON_UNITY=OFF compiles every file alone (what the PCH option pairs
# with).
option(PLATOON_UNITY "Compile the io, sweep and cli targets as unity batches" ON)
if(PLATOON_UNITY)
  set_target_properties(platoon_io platoon_sweep platoon_cli PROPERTIES UNITY_BUILD ON
                        UNITY_BUILD_BATCH_SIZE 16)
endif()
