# Drives the real `grainstorm` binary as a user or script would.
add_executable(cli_tests cli_process.cpp cli_errors_test.cpp cli_run_test.cpp cli_checkpoint_test.cpp
                         cli_sweep_test.cpp)
target_compile_definitions(cli_tests PRIVATE GRAINSTORM_CLI="$<TARGET_FILE:grainstorm>")
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main
                      grainstorm_warnings util)
add_dependencies(cli_tests grainstorm)
gtest_discover_tests(cli_tests PROPERTIES LABELS unit)
