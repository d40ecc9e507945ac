find_package(GTest REQUIRED)
include(GoogleTest)

# Every test area registers its tests with a label: `unit` (fast, also run under ASan/UBSan),
# `physics` (longer acceptance runs, Release only), `server` (real daemon over sockets), `browser`
# (the daemon's dashboard in headless Chromium), `python` (the Python client against a daemon).
set(test_areas core protocol cli analysis hardcases golden)
if(GRAINSTORM_BUILD_SERVER)
  list(APPEND test_areas server browser python)
endif()
foreach(area ${test_areas})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
