# The sweep, theory, snapshot and trajectory tooling of the paper reproduction: all fast (unit).
# The trajectory and snapshot files are read back by Debian's python3-gsd, python3-vtk9 and
# python3-ase (and ParaView's pvbatch), which import in /usr/bin/python3 only.
add_executable(analysis_tests
  theory_test.cpp statistics_test.cpp trajectory_test.cpp sweep_grid_test.cpp
  sweep_runner_test.cpp)
target_compile_definitions(analysis_tests PRIVATE
  PYTHON3="/usr/bin/python3" PVBATCH="/usr/bin/pvbatch"
  READ_BACK="${CMAKE_CURRENT_SOURCE_DIR}/read_back.py")
target_link_libraries(analysis_tests PRIVATE grainstorm_analysis GTest::gtest_main
                                             grainstorm_warnings)
gtest_discover_tests(analysis_tests PROPERTIES LABELS unit)
