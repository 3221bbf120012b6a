# The Python package `platoon` (engine/python/ and python/platoon/, docs/PYTHON.md), built with
# Debian's pybind11 (pybind11-dev) for /usr/bin/python3 (never the python3 first on PATH).
# PLATOON_PYTHON: ON, OFF or AUTO (on when pybind11 and the Python headers are found; off under
# sanitizers, whose runtime a module loaded into /usr/bin/python3 cannot bring, and in the fuzz
# build, which builds its targets alone).
#
# An extension module is a shared object, so the libraries it links are compiled as position-
# independent code when it is built (the binary's too: one build folder, one copy of each object).
# -fno-semantic-interposition keeps what PIC would otherwise cost: calls between the functions of
# a library stay direct and inlinable, as in the executable's default PIE code. No value changes.
set(PLATOON_HAVE_PYTHON OFF)
set(platoon_python_wanted ${PLATOON_PYTHON})
if(PLATOON_PYTHON STREQUAL "AUTO" AND (PLATOON_SANITIZE OR PLATOON_FUZZ))
  set(platoon_python_wanted OFF)
endif()
if(NOT platoon_python_wanted STREQUAL "OFF")
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the package is built for")
  set(PYBIND11_FINDPYTHON ON)
  if(platoon_python_wanted STREQUAL "ON")
    find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
    find_package(pybind11 2.6 CONFIG REQUIRED)
  else()
    find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(PLATOON_HAVE_PYTHON ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    add_compile_options(-fno-semantic-interposition)
  endif()
endif()
message(STATUS "platoon: Python package ${PLATOON_HAVE_PYTHON}")
