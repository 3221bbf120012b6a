# docs_commands: every command line of README.md and docs/*.md (```sh blocks) run with a small n in
# a temporary folder, or checked where it cannot run in a test (docs_commands_test.py says which),
# and each file's ```python blocks run as a notebook.
# Alone: ctest --test-dir build -R docs_commands --output-on-failure
# The ```python blocks (docs/PYTHON.md's notebook) run with the build's package when it is built.
set(docs_python_args)
if(PLATOON_HAVE_PYTHON)
  set(docs_python_args --python-path ${PROJECT_BINARY_DIR}/python)
endif()
add_test(NAME docs_commands
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_commands_test.py
                 ${PROJECT_SOURCE_DIR} $<TARGET_FILE:platoon> ${docs_python_args})
set_tests_properties(docs_commands PROPERTIES TIMEOUT 900 LABELS docs)
