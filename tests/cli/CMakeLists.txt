# CLI tests: the real binary (run_command_test.cpp) plus unit tests of the progress reporter, whose
# source lives in the `platoon` executable's folder and is compiled in here as well.
platoon_test_folder(cli)
target_sources(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/engine/cli/progress.cpp
                                ${PROJECT_SOURCE_DIR}/engine/cli/logging.cpp)
