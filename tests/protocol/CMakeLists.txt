add_executable(protocol_tests scene_parse_test.cpp scene_write_test.cpp frame_json_test.cpp
                              json_text_test.cpp base64_test.cpp)
target_link_libraries(protocol_tests PRIVATE grainstorm_protocol GTest::gtest_main grainstorm_warnings)
gtest_discover_tests(protocol_tests PROPERTIES LABELS unit)
