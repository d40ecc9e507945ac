// Grain snapshots in formats ParaView and OVITO open: legacy VTK (POLYDATA points) and extended
// XYZ. Both carry positions, velocities, diameters and, when charge is tracked, net/top/bottom
// charges.
#pragma once

#include <iosfwd>
#include <string>

#include "grainstorm/scene.hpp"
#include "grainstorm/simulation.hpp"

namespace grainstorm::analysis {

struct SnapshotInfo {
  std::string title;  // one line, no newline
  double time = 0.0;
  Box box;
  double height = 30.0;  // z extent of the cell written for extended XYZ
};

// ASCII legacy VTK, version 3.0: one vertex per grain, point data diameter[, charge, top, bottom]
// and velocity.
void write_vtk(std::ostream& out, const Snapshot& snapshot, const SnapshotInfo& info);

// Extended XYZ: count, a comment line with Lattice, Properties, pbc and Time, one line per grain
// with species "G", pos, velo, diameter, radius (OVITO's size) and charge columns.
void write_extxyz(std::ostream& out, const Snapshot& snapshot, const SnapshotInfo& info);

}  // namespace grainstorm::analysis
