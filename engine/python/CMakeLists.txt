# The Python package `platoon` (docs/PYTHON.md): the extension module platoon._platoon (this folder,
# pybind11) and the package's Python files (python/platoon/), laid out in the build tree as they
# are installed, so that PYTHONPATH=build/python imports the build's copy (the tests do):
#   build/python/platoon/__init__.py ...          the package (copied from python/platoon/)
#   build/python/platoon/sweep_labels.py          the figures' labels (scripts/sweep_labels.py:
#                                                 the frames' metadata says what the figures say)
#   build/python/platoon/_platoon.<abi>.so        the module: the command line of the binary
# `cmake --install` puts the package where /usr/bin/python3 reads it under the prefix
# (cmake/PlatoonPythonInstall.cmake).
set(package_dir ${PROJECT_BINARY_DIR}/python/platoon)
# NO_EXTRAS: no link-time optimisation of the bindings (a minute of linking for nothing here).
pybind11_add_module(platoon_python MODULE NO_EXTRAS platoon_module.cpp)
target_link_libraries(platoon_python PRIVATE platoon_cli platoon_warnings)
# The engine's symbols stay inside the module (only PyInit__platoon is exported).
target_link_options(platoon_python PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(platoon_python PROPERTIES OUTPUT_NAME _platoon
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})

file(GLOB package_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/platoon/*.py)
list(APPEND package_sources ${PROJECT_SOURCE_DIR}/scripts/sweep_labels.py)
add_custom_target(platoon_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${package_dir}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${package_sources} ${package_dir}
  COMMENT "Copying the Python package's files")
add_dependencies(platoon_python platoon_python_files)

install(CODE "set(platoon_python_package \"${package_dir}\")
              set(platoon_python \"${Python_EXECUTABLE}\")")
install(SCRIPT ${PROJECT_SOURCE_DIR}/cmake/PlatoonPythonInstall.cmake)
