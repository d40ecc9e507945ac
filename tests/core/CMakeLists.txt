# Core tests see the private headers too: like LAMMPS' style tests, each effect is tested as a unit.
add_library(core_test_support INTERFACE)
target_include_directories(core_test_support INTERFACE ${PROJECT_SOURCE_DIR}/core/src
                                                       ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(core_test_support INTERFACE grainstorm_core GTest::gtest_main)
target_compile_definitions(core_test_support INTERFACE
                           GRAINSTORM_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# Fast tests, also run under ASan/UBSan.
add_executable(core_unit_tests
  rng_test.cpp contact_law_test.cpp neighbor_list_test.cpp charge_rule_test.cpp
  added_effect_test.cpp
  frame_meter_test.cpp run_averages_test.cpp composition_test.cpp effects_test.cpp plateau_test.cpp
  scene_budget_test.cpp checkpoint_test.cpp
  periodic_seam_test.cpp removal_test.cpp)
target_link_libraries(core_unit_tests PRIVATE core_test_support grainstorm_protocol
                                              grainstorm_warnings)
gtest_discover_tests(core_unit_tests PROPERTIES LABELS unit)

# Acceptance runs of whole beds: Release only (seconds each there, minutes under sanitizers).
add_executable(core_physics_tests
  restitution_test.cpp energy_test.cpp charge_bookkeeping_test.cpp determinism_test.cpp
  settling_test.cpp paper_beds_test.cpp)
target_link_libraries(core_physics_tests PRIVATE core_test_support grainstorm_protocol
                                                 grainstorm_warnings)
gtest_discover_tests(core_physics_tests PROPERTIES LABELS physics)
