# `cmake --install`: copies the build's Python package (build/python/platoon/, module included)
# into the folder under the install prefix that /usr/bin/python3 reads:
#   the first of its site folders (site.getsitepackages(), the user's site, sys.path) that lies
#   under the prefix: /usr/local -> /usr/local/lib/python3.11/dist-packages, ~/.local (the
#   Makefile's PREFIX) -> ~/.local/lib/python3.11/site-packages, /usr -> /usr/lib/python3/dist-packages;
#   else lib/python3.<minor>/dist-packages under the prefix (Debian's layout of /usr/local, so a
#   tree installed into a staging prefix and copied to /usr/local, as the Dockerfile does, is read
#   there), with a note to put it on PYTHONPATH.
# Set by engine/python/CMakeLists.txt before this runs: platoon_python_package, platoon_python.
if(NOT EXISTS "${platoon_python_package}/__init__.py")
  message(STATUS "platoon: the Python package is not built (cmake --build the target platoon_python): not installed")
  return()
endif()
file(GLOB platoon_module "${platoon_python_package}/_platoon*.so")
if(NOT platoon_module)
  message(STATUS "platoon: the Python module is not built (cmake --build the target platoon_python): not installed")
  return()
endif()
get_filename_component(prefix_real "${CMAKE_INSTALL_PREFIX}" ABSOLUTE)
# (the interpreter resolves links in both, so that ~/.local through a linked home still matches)
execute_process(
  COMMAND "${platoon_python}" -c [=[
import os, site, sys
prefix = os.path.realpath(sys.argv[1])
paths = list(site.getsitepackages()) + [site.getusersitepackages()] + sys.path
for p in paths:
    r = os.path.realpath(p) if p else ""
    rel = os.path.relpath(r, prefix) if r else ".."
    # under the prefix itself, not under a prefix inside it (/usr/local inside /usr)
    if rel.startswith("lib" + os.sep) and "packages" in os.path.basename(r):
        print(rel + "|found")
        break
else:
    print("lib/python%d.%d/dist-packages|fallback" % sys.version_info[:2])
]=] "${prefix_real}"
  OUTPUT_VARIABLE site_line OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "platoon: ${platoon_python} could not name its site folder")
endif()
string(REPLACE "|" ";" site_parts "${site_line}")
list(GET site_parts 0 site_rel)
list(GET site_parts 1 how)
set(destination "${CMAKE_INSTALL_PREFIX}/${site_rel}")  # file(INSTALL) adds DESTDIR
file(GLOB package_files "${platoon_python_package}/*.py")
file(INSTALL ${package_files} ${platoon_module} DESTINATION "${destination}/platoon")
if(how STREQUAL "fallback")
  message(STATUS "platoon: the Python package is in ${CMAKE_INSTALL_PREFIX}/${site_rel}, which "
                 "${platoon_python} does not read: add it to PYTHONPATH")
else()
  message(STATUS "platoon: the Python package is in ${CMAKE_INSTALL_PREFIX}/${site_rel}/platoon")
endif()
