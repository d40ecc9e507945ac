#include "grainstorm/analysis/trajectory.hpp"

#include <utility>

#include "trajectory_formats.hpp"

namespace grainstorm::analysis {

std::unique_ptr<TrajectoryFile> open_trajectory(TrajectoryFormat format,
                                                const std::filesystem::path& path,
                                                std::optional<std::int64_t> through_step) {
  if (format == TrajectoryFormat::gsd) return open_gsd(path, through_step);
  return open_lammps_dump(path, through_step);
}

std::string trajectory_file_name(TrajectoryFormat format) {
  return format == TrajectoryFormat::gsd ? "trajectory.gsd" : "trajectory.lammpstrj";
}

TrajectoryRecorder::TrajectoryRecorder(const Scene& scene, std::unique_ptr<TrajectoryFile> file)
    : trajectory_(scene.output.trajectory.value_or(Trajectory{})),
      box_{scene.box.x, scene.box.y, scene.box.lid.value_or(scene.output.profile_height)},
      periodic_(scene.box.sides == Sides::periodic),
      file_(std::move(file)),
      last_(file_->last_step()) {}

void TrajectoryRecorder::record(const Simulation& sim, bool last) {
  const std::int64_t step = sim.step();
  if (last_ && step <= *last_) return;
  if (!last && step % trajectory_.every != 0) return;
  const Snapshot grains = sim.snapshot();
  file_->append({step, sim.time(), box_, periodic_, &grains});
  last_ = step;
}

std::unique_ptr<TrajectoryRecorder> record_trajectory(const Scene& scene,
                                                      const std::filesystem::path& dir,
                                                      std::optional<std::int64_t> through_step) {
  if (!scene.output.trajectory) return nullptr;
  const TrajectoryFormat format = scene.output.trajectory->format;
  std::filesystem::create_directories(dir);
  return std::make_unique<TrajectoryRecorder>(
      scene, open_trajectory(format, dir / trajectory_file_name(format), through_step));
}

}  // namespace grainstorm::analysis
