# The Python package's tests (pytest, /usr/bin/python3 -m pytest), one ctest entry per file so that
# ctest -j runs them side by side; the build's package is imported (PYTHONPATH=build/python) and
# the build's binary is what the package is compared with (PLATOON_BINARY).
#   python/test_run.py      platoon.run against `platoon run`: the same files, errors, lists, progress,
#                           the GIL released, Ctrl-C
#   python/test_sweep.py    platoon.sweep against `platoon sweep`: the same table, --seed / --set as a
#                           file saying so, Ctrl-C, progress
#   python/test_frames.py   platoon.load: one row per (job, D0), defaults filled in from the registry,
#                           links and proposal means in long form, interval kinds, the dictionary's
#                           units and labels; numpy arrays without pandas
# (docs/PYTHON.md's notebook example runs in the docs test, tests/docs.)
if(NOT PLATOON_HAVE_PYTHON)
  return()
endif()
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${python_tests})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python/${name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python/${name} PROPERTIES TIMEOUT 600 LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PLATOON_BINARY=$<TARGET_FILE:platoon>;PLATOON_SOURCE_DIR_FOR_TESTS=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=2;PYTHONDONTWRITEBYTECODE=1")
endforeach()
