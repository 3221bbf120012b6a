# The thin `platoon` command: main.cpp plus one file per subcommand, each registering itself. The
# subcommands and the command line (command_line.cpp) are an object library (every object is
# linked, so every registration is kept), which compiles beside the libraries it uses instead of
# after them (engine/CMakeLists.txt, OPTIMIZE_DEPENDENCIES); the binary adds main.cpp, the Python
# module (engine/python/) its bindings.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(platoon_cli OBJECT ${sources})
target_link_libraries(platoon_cli PUBLIC platoon::sweep CLI11::CLI11 PRIVATE platoon_warnings)
add_executable(platoon main.cpp)
target_link_libraries(platoon PRIVATE platoon_cli platoon_warnings)
set_target_properties(platoon PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(PLATOON_PCH)
  target_precompile_headers(platoon_cli PRIVATE ${platoon_pch_headers} <CLI/CLI.hpp>)
endif()

# Where the binary finds its scripts (engine/sweep/output/figure_script.h): installed, bin/platoon and
# share/platoon/scripts/ (every script a sweep runs and the modules they import: all of scripts/*.py,
# so that a new one cannot be left out); in the build tree the same layout,
# build/share/platoon/scripts a link to the checkout's scripts/.
file(GLOB platoon_scripts CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/*.py)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/platoon)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/scripts ${PROJECT_BINARY_DIR}/share/platoon/scripts SYMBOLIC)
install(TARGETS platoon RUNTIME DESTINATION bin)
install(PROGRAMS ${platoon_scripts} DESTINATION share/platoon/scripts)
