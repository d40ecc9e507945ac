# grainstormd: the JSON-RPC job server. Everything but main() is a library, for the tests.
find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET GLOBAL libpq)

# The dashboard page is compiled in: the daemon serves it with no file beside it.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/dashboard.html DASHBOARD_HTML)
configure_file(dashboard_page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/dashboard_page.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS dashboard.html)

# The daemon without its sockets (store, jobs, dispatch, methods), and with them (sessions, the
# listener): the fuzzers need only the first.
add_library(grainstorm_rpc STATIC
  batches.cpp
  dispatcher.cpp
  fleet.cpp
  frame_hub.cpp
  http_routes.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/dashboard_page.cpp
  job.cpp
  job_manager.cpp
  job_queue.cpp
  job_runner.cpp
  job_store.cpp
  line_framer.cpp
  message_line.cpp
  methods.cpp
  metrics.cpp
  notifications.cpp
  options.cpp
  params.cpp
  postgres.cpp
  postgres_store.cpp
  rpc_errors.cpp
  sqlite.cpp
  sqlite_store.cpp
  watch_set.cpp)
target_include_directories(grainstorm_rpc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(grainstorm_rpc PUBLIC GRAINSTORM_VERSION="${PROJECT_VERSION}")
target_link_libraries(grainstorm_rpc
  PUBLIC grainstorm_protocol grainstorm_analysis spdlog::spdlog SQLite::SQLite3 PkgConfig::LIBPQ
         CLI11::CLI11 Threads::Threads
  PRIVATE grainstorm_warnings)

add_library(grainstorm_server STATIC
  event_stream.cpp
  http_listener.cpp
  http_session.cpp
  listener.cpp
  session.cpp)
target_compile_definitions(grainstorm_server PUBLIC BOOST_ASIO_NO_DEPRECATED)
target_link_libraries(grainstorm_server PUBLIC grainstorm_rpc Boost::headers
                      PRIVATE grainstorm_warnings)

# GCC 12 warns (-Wtsan) that ThreadSanitizer does not model the atomic_thread_fence in Asio's
# fenced blocks; those sit beside the scheduler's mutexes, which it does model.
target_compile_options(grainstorm_server PUBLIC $<$<CXX_COMPILER_ID:GNU>:-Wno-tsan>)

add_executable(grainstormd main.cpp)
target_link_libraries(grainstormd PRIVATE grainstorm_server grainstorm_warnings)
install(TARGETS grainstormd RUNTIME DESTINATION bin)
