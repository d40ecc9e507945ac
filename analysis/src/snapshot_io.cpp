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

std::vector<double> net_charge(const Snapshot& s) {
  std::vector<double> q(s.top.size());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = s.top[i] + s.bottom[i];
  return q;
}

template <class Values>
void vtp_array(std::ostream& out, const char* type, const char* name, const Values& values) {
  out << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (const auto& v : values) out << v << '\n';
  out << "        </DataArray>\n";
}

void vtp_vectors(std::ostream& out, const char* name,
                 const std::vector<std::array<double, 3>>& values) {
  out << "        <DataArray type=\"Float64\"";
  if (name[0] != '\0') out << " Name=\"" << name << '"';
  out << " NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& v : values) out << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
  out << "        </DataArray>\n";
}

// XML text: the title is the only free text written.
std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '-')
      out += "&#45;";  // "--" may not appear in a comment
    else
      out += c;
  }
  return out;
}

}  // namespace

void write_vtp(std::ostream& out, const Snapshot& s, const SnapshotInfo& info) {
  set_precision(out);
  const std::size_t n = s.pos.size();
  out << "<?xml version=\"1.0\"?>\n<!-- " << escaped(info.title) << " -->\n"
      << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n  <PolyData>\n    <FieldData>\n"
      << "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
         "format=\"ascii\">"
      << info.time << "</DataArray>\n    </FieldData>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
      << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
      << "      <PointData Scalars=\"diameter\" Vectors=\"velocity\">\n";
  vtp_array(out, "UInt32", "id", s.id);
  vtp_array(out, "Float64", "diameter", s.diameter);
  vtp_array(out, "Int32", "contacts", s.contacts);
  vtp_vectors(out, "velocity", s.vel);
  if (has_charge(s)) {
    vtp_array(out, "Float64", "charge", net_charge(s));
    vtp_array(out, "Float64", "top", s.top);
    vtp_array(out, "Float64", "bottom", s.bottom);
  }
  out << "      </PointData>\n      <Points>\n";
  vtp_vectors(out, "", s.pos);
  out << "      </Points>\n      <Verts>\n";
  std::vector<std::size_t> connectivity(n), offsets(n);
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = i;
    offsets[i] = i + 1;
  }
  vtp_array(out, "Int64", "connectivity", connectivity);
  vtp_array(out, "Int64", "offsets", offsets);
  out << "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
}

void write_extxyz(std::ostream& out, const Snapshot& s, const SnapshotInfo& info) {
  set_precision(out);
  const bool charged = has_charge(s);
  const char* pbc = info.box.sides == Sides::periodic ? "T T F" : "F F F";
  out << s.pos.size() << '\n';
  out << "Lattice=\"" << info.box.x << " 0 0 0 " << info.box.y << " 0 0 0 " << info.height
      << "\" Properties=species:S:1:pos:R:3:velo:R:3:diameter:R:1:radius:R:1:id:I:1:contacts:I:1"
      << (charged ? ":charge:R:1:top:R:1:bottom:R:1" : "") << " pbc=\"" << pbc
      << "\" Time=" << info.time << '\n';
  for (std::size_t i = 0; i < s.pos.size(); ++i) {
    const auto& p = s.pos[i];
    const auto& v = s.vel[i];
    out << "X " << p[0] << ' ' << p[1] << ' ' << p[2] << ' ' << v[0] << ' ' << v[1] << ' ' << v[2]
        << ' ' << s.diameter[i] << ' ' << 0.5 * s.diameter[i] << ' ' << s.id[i] << ' '
        << s.contacts[i];
    if (charged) out << ' ' << s.top[i] + s.bottom[i] << ' ' << s.top[i] << ' ' << s.bottom[i];
    out << '\n';
  }
}

}  // namespace grainstorm::analysis
