cmake_minimum_required(VERSION 3.20)
project(platoon VERSION 0.1.0 DESCRIPTION "Monte Carlo safety of CACC/CACC+ platoons in emergency braking" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PLATOON_TESTS "Build the tests" ON)
option(PLATOON_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
set(PLATOON_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
set(PLATOON_MPI "AUTO" CACHE STRING "MPI support: ON, OFF or AUTO (on when found)")
set(PLATOON_PYTHON "AUTO" CACHE STRING "The Python package: ON, OFF or AUTO (on when pybind11 is found)")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
# ccache caches files built with a precompiled header (engine/CMakeLists.txt) only with these
# sloppiness settings; without them it compiles such files uncached (correct, slower).
if(CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache" AND NOT CMAKE_CXX_COMPILER_LAUNCHER MATCHES "env")
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
      ${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
include(PlatoonDependencies)
include(PlatoonWarnings)
include(PlatoonPython)

add_subdirectory(engine)
if(PLATOON_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PLATOON_FUZZ)
  add_subdirectory(fuzz)
endif()
