# Benchmarks: measured, never asserted. Each prints particle-steps per second and a ratio against a
# baseline measured in the same run.
add_executable(effect_cost effect_cost.cpp)
target_link_libraries(effect_cost PRIVATE grainstorm_protocol grainstorm_warnings)
target_compile_definitions(effect_cost PRIVATE GRAINSTORM_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

add_executable(peer_bed peer_bed.cpp)
target_link_libraries(peer_bed PRIVATE grainstorm_core grainstorm_warnings)

# How long a cache line takes between the two CPUs (bench/peers.sh prints it by each two-core run).
add_executable(handoff handoff.cpp)
target_link_libraries(handoff PRIVATE Threads::Threads grainstorm_warnings)

# Checks the cost model's estimates against real runs of 100 to 10^5 grains.
add_executable(cost_check cost_check.cpp)
target_link_libraries(cost_check PRIVATE grainstorm_core grainstorm_warnings)

# Micro-benchmarks of the hot loops; they see the core's private headers, like its unit tests.
find_package(benchmark REQUIRED)
add_executable(micro micro.cpp)
target_include_directories(micro PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(micro PRIVATE grainstorm_core benchmark::benchmark grainstorm_warnings)

# A million-step soak of a paper bed with every guard on (a benchmark, not a test).
add_executable(soak soak.cpp)
target_link_libraries(soak PRIVATE grainstorm_protocol grainstorm_warnings)
target_compile_definitions(soak PRIVATE GRAINSTORM_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# What a third client sees while others lean on the daemon (docs/server.md, Limits). It starts
# grainstormd with the server tests' helper and looks into its store with theirs.
if(TARGET grainstormd)
  find_package(SQLite3 REQUIRED)
  add_executable(hostile_load hostile_load.cpp ${PROJECT_SOURCE_DIR}/tests/server/daemon.cpp
                              ${PROJECT_SOURCE_DIR}/tests/server/store_probe.cpp)
  target_include_directories(hostile_load PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)
  target_compile_definitions(hostile_load PRIVATE GRAINSTORMD="$<TARGET_FILE:grainstormd>")
  target_link_libraries(hostile_load PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3 PkgConfig::LIBPQ
                                             Threads::Threads grainstorm_warnings)
  add_dependencies(hostile_load grainstormd)

  # A fleet's throughput, PostgreSQL's per-job cost and the re-queue latency (bench/fleet.sh).
  find_package(GTest REQUIRED)  # the server tests' socket helper reports through it
  add_executable(fleet fleet.cpp ${PROJECT_SOURCE_DIR}/tests/server/daemon.cpp
                       ${PROJECT_SOURCE_DIR}/tests/server/rpc_socket.cpp)
  target_include_directories(fleet PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)
  target_compile_definitions(fleet PRIVATE GRAINSTORMD="$<TARGET_FILE:grainstormd>")
  target_link_libraries(fleet PRIVATE nlohmann_json::nlohmann_json GTest::gtest PkgConfig::LIBPQ
                                      Threads::Threads grainstorm_warnings)
  add_dependencies(fleet grainstormd)
endif()

# Checkpoint size, time and throughput cost against N (docs/performance.md, Checkpoints).
find_package(SQLite3 REQUIRED)
add_executable(checkpoint checkpoint.cpp)
target_link_libraries(checkpoint PRIVATE grainstorm_protocol SQLite::SQLite3 grainstorm_warnings)
target_compile_definitions(checkpoint PRIVATE GRAINSTORM_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
