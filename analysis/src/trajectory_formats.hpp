// The two trajectory formats behind open_trajectory().
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>

#include "grainstorm/analysis/trajectory.hpp"

namespace grainstorm::analysis {

std::unique_ptr<TrajectoryFile> open_gsd(const std::filesystem::path& path,
                                         std::optional<std::int64_t> through_step);
std::unique_ptr<TrajectoryFile> open_lammps_dump(const std::filesystem::path& path,
                                                 std::optional<std::int64_t> through_step);

}  // namespace grainstorm::analysis
