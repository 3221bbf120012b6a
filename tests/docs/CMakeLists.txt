# docs_commands: every command line of README.md and docs/*.md (```sh blocks) run with a small n in
# a temporary folder, or checked where it cannot run in a test (docs_commands_test.py says which).
# Alone: ctest --test-dir build -R docs_commands --output-on-failure
add_test(NAME docs_commands
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_commands_test.py
                 ${PROJECT_SOURCE_DIR} $<TARGET_FILE:platoon>)
set_tests_properties(docs_commands PROPERTIES TIMEOUT 900 LABELS docs)
