# Tests mirror engine/: tests/<folder>/*_test.cpp (subfolders included, as tests/sweep/run/) become one
# Catch2 executable per folder, test_<folder>.
# A folder may hold a CMakeLists.txt of its own to add more (scripts, fixtures); it then calls
# platoon_test_folder() itself.
add_library(platoon_test_main STATIC test_main.cpp)
target_link_libraries(platoon_test_main PUBLIC Catch2::Catch2)
target_compile_options(platoon_test_main PRIVATE $<$<CONFIG:Release>:-O1>)  # see below

# Each folder links the lowest layer it tests: the core tests must build without JSON.
set(platoon_test_lib_core platoon::core)
set(platoon_test_lib_model platoon::core)
set(platoon_test_lib_kernel platoon::core)
set(platoon_test_lib_stats platoon::core)
set(platoon_test_lib_stability platoon::core)
set(platoon_test_lib_io platoon::io)
set(platoon_test_lib_regression platoon::io)

function(platoon_test_folder dir)
  # Paths from the project root: a folder's own CMakeLists.txt calls this from tests/<dir>/.
  set(lib ${platoon_test_lib_${dir}})
  if(NOT lib)
    set(lib platoon::sweep)
  endif()
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${dir}/*_test.cpp)
  if(srcs)
    add_executable(test_${dir} ${srcs})
    target_link_libraries(test_${dir} PRIVATE platoon_test_main ${lib} platoon_warnings)
    target_include_directories(test_${dir} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    # The suites' own code is not hot (the kernel and the sample loops are in the libraries, built
    # as they ship): -O1 instead of Release's -O3 compiles a test file with about 27 % less CPU
    # (six files: 35.8 s -> 26.2 s), a minute of CI's test stage (issue 36).
    target_compile_options(test_${dir} PRIVATE $<$<CONFIG:Release>:-O1>)
    target_compile_definitions(test_${dir} PRIVATE
      PLATOON_BINARY="$<TARGET_FILE:platoon>"
      PLATOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    if(lib STREQUAL "platoon::sweep")
      add_dependencies(test_${dir} platoon)  # these tests run the real binary
    endif()
    # -w NoTests: a test whose name ctest cannot pass back to Catch (a ";" in it) fails instead of
    # silently running nothing.
    catch_discover_tests(test_${dir} TEST_PREFIX "${dir}/" EXTRA_ARGS -w NoTests PROPERTIES TIMEOUT 600)
  endif()
endfunction()

foreach(dir core model kernel stats stability io sweep studies cli regression faults mpi scripts docs
            python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  else()
    platoon_test_folder(${dir})
  endif()
endforeach()
