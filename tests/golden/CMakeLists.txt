# Golden-state tests (golden_test.cpp): the bits of every shipped scene and hard case on 1 and 2
# threads against the references in cases/. Fast enough to run under the sanitizers too.
add_executable(golden_tests golden_test.cpp)
target_compile_definitions(golden_tests PRIVATE GRAINSTORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(golden_tests PRIVATE grainstorm_protocol GTest::gtest_main grainstorm_warnings)
gtest_discover_tests(golden_tests PROPERTIES LABELS unit)
