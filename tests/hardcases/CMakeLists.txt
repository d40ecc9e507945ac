# The hard-case suite: scenes with assertions (cases/*.json + *.expect.json, hardcase_runner.hpp),
# one binary per label so that short cases also run under the sanitizers. Plus the guards' own
# tests and the randomized valid-scene test.
foreach(label unit physics)
  add_executable(hardcase_${label}_tests hardcase_test.cpp hardcase_runner.cpp)
  target_compile_definitions(hardcase_${label}_tests PRIVATE HARDCASE_LABEL="${label}"
                             GRAINSTORM_HARDCASES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/cases")
  target_link_libraries(hardcase_${label}_tests PRIVATE grainstorm_protocol GTest::gtest_main
                                                        grainstorm_warnings)
  gtest_discover_tests(hardcase_${label}_tests PROPERTIES LABELS ${label})
endforeach()

add_executable(numerics_tests guard_test.cpp resolution_test.cpp cost_model_test.cpp)
target_link_libraries(numerics_tests PRIVATE grainstorm_protocol GTest::gtest_main
                                             grainstorm_warnings)
gtest_discover_tests(numerics_tests PROPERTIES LABELS unit)

add_executable(hardcase_cli_tests cli_failure_test.cpp ${PROJECT_SOURCE_DIR}/tests/cli/cli_process.cpp)
target_include_directories(hardcase_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_compile_definitions(hardcase_cli_tests PRIVATE GRAINSTORM_CLI="$<TARGET_FILE:grainstorm>")
target_link_libraries(hardcase_cli_tests PRIVATE GTest::gtest_main grainstorm_warnings)
add_dependencies(hardcase_cli_tests grainstorm)
gtest_discover_tests(hardcase_cli_tests PROPERTIES LABELS unit)

# Random valid scenes, a bounded number per test run; a failing seed is printed with its replay.
add_executable(random_scenes_test random_scenes_test.cpp)
target_link_libraries(random_scenes_test PRIVATE grainstorm_protocol grainstorm_warnings)
add_test(NAME random_valid_scenes COMMAND random_scenes_test --count 40 --first-seed 1)
set_tests_properties(random_valid_scenes PROPERTIES LABELS unit)
