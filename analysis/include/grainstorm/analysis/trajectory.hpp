// Trajectories (output.trajectory): every grain's state every `every` steps, appended to one file
// that a run resumed from a checkpoint goes on with. Two formats: GSD in HOOMD-blue's schema
// (gsd_trajectory.cpp) and the LAMMPS text dump (lammps_dump.cpp); docs/trajectories.md says
// what each frame holds.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "grainstorm/scene.hpp"
#include "grainstorm/simulation.hpp"

namespace grainstorm::analysis {

struct TrajectoryFrame {
  std::int64_t step = 0;
  double time = 0.0;
  std::array<double, 3> box{};  // x, y and the height (the lid, else output.profile_height)
  bool periodic = true;         // in x and y
  const Snapshot* grains = nullptr;
};

class TrajectoryFile {
 public:
  virtual ~TrajectoryFile() = default;
  // Appends one frame, handed to the operating system when it returns.
  virtual void append(const TrajectoryFrame& frame) = 0;
  // The step of the last frame in the file; none when it holds none.
  virtual std::optional<std::int64_t> last_step() const = 0;
  // Waits until what was appended is on disk (before a checkpoint that counts it is written).
  virtual void sync() = 0;
};

// Opens `path` to append frames to. With `through_step`, a file already there keeps its frames up
// to that step (what a run that goes on from a checkpoint there has already written) and drops
// the later ones; without it, the file is made anew. Throws std::runtime_error for a file this
// program did not write or cannot read.
std::unique_ptr<TrajectoryFile> open_trajectory(TrajectoryFormat format,
                                                const std::filesystem::path& path,
                                                std::optional<std::int64_t> through_step);

// "trajectory.gsd" or "trajectory.lammpstrj".
std::string trajectory_file_name(TrajectoryFormat format);

// Writes a run's frames: at every step boundary that is a multiple of `every` (step 0 included)
// and at the run's last step, each step once.
class TrajectoryRecorder {
 public:
  TrajectoryRecorder(const Scene& scene, std::unique_ptr<TrajectoryFile> file);
  // From Observer::at_step, and once after run() returns.
  void record(const Simulation& sim, bool last = false);
  void sync() { file_->sync(); }

 private:
  Trajectory trajectory_;
  std::array<double, 3> box_;
  bool periodic_;
  std::unique_ptr<TrajectoryFile> file_;
  std::optional<std::int64_t> last_;
};

// The recorder of the scene's output.trajectory, into `dir` (made if missing) under
// trajectory_file_name(); none when the scene has no trajectory. `through_step` as in
// open_trajectory().
std::unique_ptr<TrajectoryRecorder> record_trajectory(const Scene& scene,
                                                      const std::filesystem::path& dir,
                                                      std::optional<std::int64_t> through_step);

}  // namespace grainstorm::analysis
