# The sweep, theory and snapshot tooling of the paper reproduction: all fast (unit).
add_executable(analysis_tests
  theory_test.cpp statistics_test.cpp snapshot_io_test.cpp sweep_grid_test.cpp
  sweep_runner_test.cpp)
target_link_libraries(analysis_tests PRIVATE grainstorm_analysis GTest::gtest_main
                                             grainstorm_warnings)
gtest_discover_tests(analysis_tests PROPERTIES LABELS unit)
