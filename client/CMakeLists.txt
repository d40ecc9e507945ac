# The `grainstorm` CLI: one file per subcommand, registered in main.cpp.
find_package(Boost 1.74 REQUIRED)
add_executable(grainstorm
  remote_commands.cpp job_stream.cpp rpc_client.cpp
  main.cpp
  run_command.cpp
  validate_command.cpp
  accuracy_command.cpp
  accuracy_study.cpp
  scene_file.cpp
  human_output.cpp
  progress_bar.cpp
  interrupt.cpp
  run_files.cpp file_io.cpp
  suggest.cpp
  sweep_command.cpp)
target_compile_definitions(grainstorm PRIVATE GRAINSTORM_VERSION="${PROJECT_VERSION}")
# Asio's fences: see server/CMakeLists.txt.
target_compile_options(grainstorm PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-tsan>)
target_link_libraries(grainstorm PRIVATE Boost::headers grainstorm_protocol grainstorm_analysis CLI11::CLI11 grainstorm_warnings)
