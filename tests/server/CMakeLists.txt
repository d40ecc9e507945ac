# grainstormd's tests. `unit`: its parts in-process (also under ASan); `server`: a real daemon
# driven over TCP (the tsan preset runs these).
add_executable(server_unit_tests
  line_framer_test.cpp
  message_line_test.cpp
  dispatcher_test.cpp
  job_queue_test.cpp
  job_store_test.cpp
  rpc_errors_test.cpp)
target_link_libraries(server_unit_tests PRIVATE grainstorm_server GTest::gtest_main
                      grainstorm_warnings)
# Listed from the sources (not discovered), so that each test can carry both labels: discovery
# splits a list of labels into separate properties.
gtest_add_tests(TARGET server_unit_tests TEST_LIST server_unit_test_names)
set_tests_properties(${server_unit_test_names} PROPERTIES LABELS "unit;server")

find_package(SQLite3 REQUIRED)  # the tests look into the store beside the daemon
add_executable(server_daemon_tests
  daemon.cpp
  rpc_socket.cpp
  bystander.cpp
  store_probe.cpp
  ../cli/cli_process.cpp
  jobs_test.cpp
  protocol_errors_test.cpp
  streaming_test.cpp
  durability_test.cpp
  client_commands_test.cpp
  crash_classes_test.cpp
  starvation_test.cpp
  checkpoint_test.cpp)
target_include_directories(server_daemon_tests PRIVATE ../cli)
target_compile_definitions(server_daemon_tests PRIVATE
  GRAINSTORMD="$<TARGET_FILE:grainstormd>" GRAINSTORM_CLI="$<TARGET_FILE:grainstorm>")
target_link_libraries(server_daemon_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main
                      SQLite::SQLite3 Threads::Threads grainstorm_warnings)
add_dependencies(server_daemon_tests grainstormd grainstorm)
gtest_discover_tests(server_daemon_tests PROPERTIES LABELS server TIMEOUT 300)
