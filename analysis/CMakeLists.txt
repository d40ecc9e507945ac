# Sweeps, the Eq. 1-3 theory and its fit, snapshot and trajectory writers: the tooling of the paper reproduction
# (docs/reproduction.md). Built on the public core API and the protocol; the core knows nothing of it.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(grainstorm_analysis STATIC
  src/statistics.cpp
  src/theory.cpp
  src/snapshot_io.cpp
  src/trajectory.cpp
  src/gsd_trajectory.cpp
  src/lammps_dump.cpp
  src/sweep_grid.cpp
  src/sweep_grid_json.cpp
  src/run_probe.cpp
  src/sweep_runner.cpp
  src/ensemble.cpp
  src/sweep_output.cpp)
target_include_directories(grainstorm_analysis PUBLIC include)
target_link_libraries(grainstorm_analysis PUBLIC grainstorm_core grainstorm_protocol Eigen3::Eigen
                      Threads::Threads PRIVATE grainstorm_warnings)
