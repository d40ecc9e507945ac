#include "grainstorm/analysis/snapshot_io.hpp"

#include <limits>
#include <ostream>
#include <vector>

namespace grainstorm::analysis {

namespace {

bool has_charge(const Snapshot& s) {
  return !s.top.empty() && s.top.size() == s.pos.size();
}

void set_precision(std::ostream& out) {
  out.precision(std::numeric_limits<double>::max_digits10);
}

void vtk_scalars(std::ostream& out, const char* name, const std::vector<double>& values) {
  out << "SCALARS " << name << " double 1\nLOOKUP_TABLE default\n";
  for (double v : values) out << v << '\n';
}

std::vector<double> net_charge(const Snapshot& s) {
  std::vector<double> q(s.top.size());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = s.top[i] + s.bottom[i];
  return q;
}

}  // namespace

void write_vtk(std::ostream& out, const Snapshot& s, const SnapshotInfo& info) {
  set_precision(out);
  const std::size_t n = s.pos.size();
  out << "# vtk DataFile Version 3.0\n" << info.title << " t=" << info.time << '\n';
  out << "ASCII\nDATASET POLYDATA\nPOINTS " << n << " double\n";
  for (const auto& p : s.pos) out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  out << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (std::size_t i = 0; i < n; ++i) out << "1 " << i << '\n';
  out << "POINT_DATA " << n << '\n';
  vtk_scalars(out, "diameter", s.diameter);
  if (has_charge(s)) {
    vtk_scalars(out, "charge", net_charge(s));
    vtk_scalars(out, "top", s.top);
    vtk_scalars(out, "bottom", s.bottom);
  }
  out << "VECTORS velocity double\n";
  for (const auto& v : s.vel) out << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
}

void write_extxyz(std::ostream& out, const Snapshot& s, const SnapshotInfo& info) {
  set_precision(out);
  const bool charged = has_charge(s);
  const char* pbc = info.box.sides == Sides::periodic ? "T T F" : "F F F";
  out << s.pos.size() << '\n';
  out << "Lattice=\"" << info.box.x << " 0 0 0 " << info.box.y << " 0 0 0 " << info.height
      << "\" Properties=species:S:1:pos:R:3:velo:R:3:diameter:R:1:radius:R:1"
      << (charged ? ":charge:R:1:top:R:1:bottom:R:1" : "") << " pbc=\"" << pbc
      << "\" Time=" << info.time << '\n';
  for (std::size_t i = 0; i < s.pos.size(); ++i) {
    const auto& p = s.pos[i];
    const auto& v = s.vel[i];
    out << "G " << p[0] << ' ' << p[1] << ' ' << p[2] << ' ' << v[0] << ' ' << v[1] << ' ' << v[2]
        << ' ' << s.diameter[i] << ' ' << 0.5 * s.diameter[i];
    if (charged) out << ' ' << s.top[i] + s.bottom[i] << ' ' << s.top[i] << ' ' << s.bottom[i];
    out << '\n';
  }
}

}  // namespace grainstorm::analysis
