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
