# Benchmarks: measured, never asserted. Each prints particle-steps per second and a ratio against a
# baseline measured in the same run.
add_executable(effect_cost effect_cost.cpp)
target_link_libraries(effect_cost PRIVATE grainstorm_protocol grainstorm_warnings)
target_compile_definitions(effect_cost PRIVATE GRAINSTORM_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

add_executable(peer_bed peer_bed.cpp)
target_link_libraries(peer_bed PRIVATE grainstorm_core grainstorm_warnings)
