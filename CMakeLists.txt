cmake_minimum_required(VERSION 3.25)
project(grainstorm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GRAINSTORM_WERROR "Treat warnings as errors in our own code" ON)
option(GRAINSTORM_BUILD_SERVER "Build grainstormd" ON)
option(GRAINSTORM_BUILD_BENCH "Build Google Benchmark micro-benchmarks" ON)

# Warnings apply to our targets only (through this interface library), never to third-party headers.
add_library(grainstorm_warnings INTERFACE)
target_compile_options(grainstorm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(GRAINSTORM_WERROR)
  target_compile_options(grainstorm_warnings INTERFACE -Werror)
endif()

find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

enable_testing()

add_subdirectory(core)
add_subdirectory(protocol)
add_subdirectory(analysis)
add_subdirectory(client)
if(GRAINSTORM_BUILD_SERVER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt)
  add_subdirectory(server)
endif()
add_subdirectory(tests)
if(GRAINSTORM_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
