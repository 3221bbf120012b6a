# The thin `platoon` command: main.cpp plus one file per subcommand, each registering itself.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(platoon ${sources})
target_link_libraries(platoon PRIVATE platoon::sweep CLI11::CLI11 platoon_warnings)
set_target_properties(platoon PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
