# grainstormd's tests. `unit`: its parts in-process (also under ASan); `server`: a real daemon
# driven over TCP (the tsan preset runs these).
add_executable(server_unit_tests
  line_framer_test.cpp
  message_line_test.cpp
  dispatcher_test.cpp
  http_routes_test.cpp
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
  http_client.cpp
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
  checkpoint_test.cpp
  fleet_test.cpp
  batch_test.cpp
  http_test.cpp)
target_include_directories(server_daemon_tests PRIVATE ../cli)
target_compile_definitions(server_daemon_tests PRIVATE
  GRAINSTORMD="$<TARGET_FILE:grainstormd>" GRAINSTORM_CLI="$<TARGET_FILE:grainstorm>")
target_link_libraries(server_daemon_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main
                      SQLite::SQLite3 PkgConfig::LIBPQ Threads::Threads grainstorm_warnings)
add_dependencies(server_daemon_tests grainstormd grainstorm)
# The daemons on SQLite (the fleet tests skip), and every test again with each daemon on a
# database of its own in a throwaway PostgreSQL cluster that the `postgres` fixture starts (as an
# unprivileged user, on a Unix socket in a short path of its own) and removes.
gtest_discover_tests(server_daemon_tests PROPERTIES LABELS server TIMEOUT 300)
string(MD5 cluster_tag "${CMAKE_BINARY_DIR}")
string(SUBSTRING "${cluster_tag}" 0 10 cluster_tag)
set(pg_cluster "/tmp/grainstorm-pg-${cluster_tag}")
set(pg_script "${PROJECT_SOURCE_DIR}/scripts/pg-test-cluster.sh")
add_test(NAME postgres.cluster_start COMMAND ${pg_script} start ${pg_cluster})
add_test(NAME postgres.cluster_stop COMMAND ${pg_script} stop ${pg_cluster})
set_tests_properties(postgres.cluster_start PROPERTIES FIXTURES_SETUP postgres LABELS postgres)
set_tests_properties(postgres.cluster_stop PROPERTIES FIXTURES_CLEANUP postgres LABELS postgres)
gtest_discover_tests(server_daemon_tests TEST_PREFIX postgres.
  PROPERTIES LABELS postgres TIMEOUT 300 FIXTURES_REQUIRED postgres
             ENVIRONMENT GRAINSTORM_TEST_PG_HOST=${pg_cluster})
