# The `grainstorm` CLI: one file per subcommand, registered in main.cpp.
add_executable(grainstorm
  main.cpp
  run_command.cpp
  validate_command.cpp
  scene_file.cpp
  human_output.cpp
  progress_bar.cpp
  interrupt.cpp
  run_files.cpp)
target_link_libraries(grainstorm PRIVATE grainstorm_protocol CLI11::CLI11 grainstorm_warnings)
