// Grain snapshots in formats ParaView, OVITO and ASE open with their default readers: VTK XML
// PolyData (.vtp) and extended XYZ. Both carry ids, positions, velocities, diameters, contact
// counts and, when charge is tracked, net/top/bottom charges.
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

// VTK XML PolyData, ASCII: one vertex per grain; point data id, diameter, contacts, velocity[,
// charge, top, bottom] (vtkXMLPolyDataReader loads every array by default); field data
// TimeValue, which ParaView takes as the time of the file.
void write_vtp(std::ostream& out, const Snapshot& snapshot, const SnapshotInfo& info);

// Extended XYZ: count, a comment line with Lattice, Properties, pbc and Time, one line per grain
// with species "X" (the dummy element, so that ASE reads it), pos, velo, diameter, radius
// (OVITO's size), id, contacts and charge columns.
void write_extxyz(std::ostream& out, const Snapshot& snapshot, const SnapshotInfo& info);

}  // namespace grainstorm::analysis
