file(GLOB protocol_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(grainstorm_protocol STATIC ${protocol_sources})
target_include_directories(grainstorm_protocol PUBLIC include)
target_link_libraries(grainstorm_protocol PUBLIC grainstorm_core nlohmann_json::nlohmann_json
                      PRIVATE grainstorm_warnings)
