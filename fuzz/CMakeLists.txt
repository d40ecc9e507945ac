# libFuzzer targets (clang only: the `fuzz` preset). Each is also a ctest test, labelled `fuzz`,
# that runs a fixed number of inputs from the committed corpus and its mutations: the same cost in
# CI whatever the machine, and new inputs go to a scratch directory, not into the repository.
# Inputs per run: about 15 s (scene) and 30 s (rpc) on the 2-core test machine.
set(scene_fuzz_runs 100000 CACHE STRING "Inputs the scene fuzz test runs")
set(rpc_fuzz_runs 30000 CACHE STRING "Inputs the rpc fuzz test runs")

foreach(target scene_fuzz rpc_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE grainstorm_warnings)
endforeach()
target_link_libraries(scene_fuzz PRIVATE grainstorm_protocol)
target_link_libraries(rpc_fuzz PRIVATE grainstorm_rpc)

foreach(corpus scene rpc)
  add_test(NAME ${corpus}_fuzz
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${corpus}_fuzz>
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus} ${${corpus}_fuzz_runs}
                   -dict=${CMAKE_CURRENT_SOURCE_DIR}/json.dict)
  set_tests_properties(${corpus}_fuzz PROPERTIES LABELS fuzz TIMEOUT 1200)
endforeach()
