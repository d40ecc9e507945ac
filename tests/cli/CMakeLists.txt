# Drives the real `grainstorm` binary as a user or script would.
add_executable(cli_tests cli_process.cpp cli_errors_test.cpp cli_run_test.cpp cli_checkpoint_test.cpp
                         cli_sweep_test.cpp)
target_compile_definitions(cli_tests PRIVATE GRAINSTORM_CLI="$<TARGET_FILE:grainstorm>")
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main
                      grainstorm_warnings util)
add_dependencies(cli_tests grainstorm)
gtest_discover_tests(cli_tests PROPERTIES LABELS unit)

# scripts/plot_run.py on two tiny runs of the real binary, and its error for a directory without
# frames (tests/cli/plot_run_check.py). Needs Debian's python3 with matplotlib; skipped without it.
if(EXISTS /usr/bin/python3)
  add_test(NAME cli.plot_run
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_run_check.py
                   $<TARGET_FILE:grainstorm> ${PROJECT_SOURCE_DIR}/scripts/plot_run.py)
  set_tests_properties(cli.plot_run PROPERTIES LABELS unit TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()
