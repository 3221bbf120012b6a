# The thin `platoon` command: main.cpp plus one file per subcommand, each registering itself. They
# are an object library (every object is linked, so every registration is kept), which compiles
# beside the libraries it uses instead of after them (engine/CMakeLists.txt, OPTIMIZE_DEPENDENCIES).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(platoon_cli OBJECT ${sources})
target_link_libraries(platoon_cli PUBLIC platoon::sweep CLI11::CLI11 PRIVATE platoon_warnings)
add_executable(platoon)
target_link_libraries(platoon PRIVATE platoon_cli)
set_target_properties(platoon PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(PLATOON_PCH)
  target_precompile_headers(platoon_cli PRIVATE ${platoon_pch_headers} <CLI/CLI.hpp>)
endif()

# Where the binary finds its scripts (engine/sweep/output/figure_script.h): installed, bin/platoon and
# share/platoon/scripts/ (the figure and page scripts and the module they import); in the build
# tree the same layout, build/share/platoon/scripts a link to the checkout's scripts/.
set(platoon_scripts plot_figures.py plot_contrasts.py plot_fig4.py write_page.py sweep_labels.py
                    plot_setup.py)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/platoon)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/scripts ${PROJECT_BINARY_DIR}/share/platoon/scripts SYMBOLIC)
install(TARGETS platoon RUNTIME DESTINATION bin)
list(TRANSFORM platoon_scripts PREPEND ${PROJECT_SOURCE_DIR}/scripts/)
install(PROGRAMS ${platoon_scripts} DESTINATION share/platoon/scripts)
