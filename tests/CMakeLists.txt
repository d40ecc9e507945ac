find_package(GTest REQUIRED)
include(GoogleTest)

# Every test area registers its tests with a label: `unit` (fast, also run under ASan/UBSan),
# `physics` (longer acceptance runs, Release only), `server` (real daemon over sockets).
foreach(area core protocol cli server)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
