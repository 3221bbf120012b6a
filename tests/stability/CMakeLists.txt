# The region and |rH| tests build against platoon::core alone (no JSON); the stability sweep's
# tests (it is a study: engine/studies/) are in tests/studies/.
function(platoon_stability_test name lib)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE platoon_test_main ${lib} platoon_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)  # as tests/CMakeLists.txt
  target_compile_definitions(${name} PRIVATE
    PLATOON_BINARY="$<TARGET_FILE:platoon>"
    PLATOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  catch_discover_tests(${name} TEST_PREFIX "stability/" PROPERTIES TIMEOUT 600)
endfunction()

platoon_stability_test(test_stability platoon::core
  string_stability_region_test.cpp transfer_function_test.cpp)
