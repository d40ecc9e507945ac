// The snapshot files parse back: headers, counts, columns and values as ParaView / OVITO read them.
#include "grainstorm/analysis/snapshot_io.hpp"

#include <gtest/gtest.h>

#include <iterator>
#include <map>
#include <sstream>
#include <string>

namespace grainstorm::analysis {
namespace {

Snapshot three_grains(bool charged) {
  Snapshot s;
  s.pos = {{0.5, 1.0, 0.55}, {7.5, 2.0, 1.5}, {3.0, 3.0, 12.25}};
  s.vel = {{0, 0, 2.7}, {0.1, -0.2, 0.3}, {0, 0, -1}};
  s.diameter = {1.0, 0.95, 1.05};
  if (charged) {
    s.top = {-1.0, -3.5, -40.0};
    s.bottom = {1.0, 2.0, 0.5};
  }
  return s;
}

SnapshotInfo info() {
  SnapshotInfo i;
  i.title = "test bed";
  i.time = 12.5;
  i.box = Box{};
  i.height = 30.0;
  return i;
}

// Legacy VTK: header, POINTS, VERTICES and every POINT_DATA array with one value per point.
struct Vtk {
  std::size_t points = 0;
  std::vector<double> coords;
  std::map<std::string, std::vector<double>> scalars;
  std::vector<double> velocity;
};

Vtk parse_vtk(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "# vtk DataFile Version 3.0");
  std::getline(in, line);  // title
  std::getline(in, line);
  EXPECT_EQ(line, "ASCII");
  std::getline(in, line);
  EXPECT_EQ(line, "DATASET POLYDATA");
  Vtk v;
  std::string word, type;
  in >> word >> v.points >> type;
  EXPECT_EQ(word, "POINTS");
  EXPECT_EQ(type, "double");
  v.coords.resize(3 * v.points);
  for (double& c : v.coords) in >> c;
  std::size_t cells = 0, size = 0;
  in >> word >> cells >> size;
  EXPECT_EQ(word, "VERTICES");
  EXPECT_EQ(cells, v.points);
  EXPECT_EQ(size, 2 * v.points);
  for (std::size_t i = 0; i < cells; ++i) {
    std::size_t one = 0, id = 0;
    in >> one >> id;
    EXPECT_EQ(one, 1u);
    EXPECT_EQ(id, i);
  }
  std::size_t n = 0;
  in >> word >> n;
  EXPECT_EQ(word, "POINT_DATA");
  EXPECT_EQ(n, v.points);
  while (in >> word) {
    std::string name;
    in >> name >> type;
    if (word == "SCALARS") {
      int components = 0;
      std::string lookup, table;
      in >> components >> lookup >> table;
      EXPECT_EQ(components, 1);
      EXPECT_EQ(lookup, "LOOKUP_TABLE");
      auto& values = v.scalars[name];
      values.resize(n);
      for (double& x : values) in >> x;
    } else {
      EXPECT_EQ(word, "VECTORS");
      v.velocity.resize(3 * n);
      for (double& x : v.velocity) in >> x;
    }
    EXPECT_FALSE(in.fail()) << name;
  }
  return v;
}

TEST(SnapshotIo, VtkParsesBackWithChargeArrays) {
  std::ostringstream out;
  write_vtk(out, three_grains(true), info());
  const Vtk v = parse_vtk(out.str());
  ASSERT_EQ(v.points, 3u);
  EXPECT_DOUBLE_EQ(v.coords[8], 12.25);
  ASSERT_EQ(v.scalars.count("charge"), 1u);
  EXPECT_DOUBLE_EQ(v.scalars.at("charge")[1], -1.5);
  EXPECT_DOUBLE_EQ(v.scalars.at("diameter")[2], 1.05);
  EXPECT_DOUBLE_EQ(v.scalars.at("top")[2], -40.0);
  EXPECT_DOUBLE_EQ(v.scalars.at("bottom")[1], 2.0);
  EXPECT_DOUBLE_EQ(v.velocity[2], 2.7);
}

TEST(SnapshotIo, VtkWithoutChargeHasOnlyDiameterAndVelocity) {
  std::ostringstream out;
  write_vtk(out, three_grains(false), info());
  const Vtk v = parse_vtk(out.str());
  EXPECT_EQ(v.scalars.size(), 1u);
  EXPECT_EQ(v.velocity.size(), 9u);
}

// Extended XYZ: the count line, a comment line with Lattice (9 numbers) and Properties whose column
// widths add up to the tokens of every grain line.
void check_extxyz(const std::string& text, std::size_t expect_columns) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(std::stoul(line), 3u);
  std::getline(in, line);
  const std::string lattice_key = "Lattice=\"";
  const auto lattice_at = line.find(lattice_key);
  ASSERT_NE(lattice_at, std::string::npos) << line;
  const auto lattice_begin = lattice_at + lattice_key.size();
  std::istringstream lattice(
      line.substr(lattice_begin, line.find('"', lattice_begin) - lattice_begin));
  std::vector<double> cell{std::istream_iterator<double>(lattice), {}};
  ASSERT_EQ(cell.size(), 9u);
  EXPECT_DOUBLE_EQ(cell[0], 8.0);
  EXPECT_DOUBLE_EQ(cell[8], 30.0);
  EXPECT_NE(line.find("pbc=\"T T F\""), std::string::npos) << line;
  const std::string props_key = "Properties=";
  const auto props_at = line.find(props_key);
  ASSERT_NE(props_at, std::string::npos) << line;
  const auto props_begin = props_at + props_key.size();
  std::istringstream props(line.substr(props_begin, line.find(' ', props_begin) - props_begin));
  std::string name, type, width;
  std::size_t columns = 0;
  bool has_pos = false;
  while (std::getline(props, name, ':') && std::getline(props, type, ':') &&
         std::getline(props, width, ':')) {
    EXPECT_TRUE(type == "S" || type == "R" || type == "I" || type == "L") << type;
    columns += std::stoul(width);
    has_pos = has_pos || (name == "pos" && width == "3");
  }
  EXPECT_TRUE(has_pos);
  EXPECT_EQ(columns, expect_columns);
  std::size_t grains = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::vector<std::string> tokens{std::istream_iterator<std::string>(row), {}};
    EXPECT_EQ(tokens.size(), columns) << line;
    EXPECT_EQ(tokens.front(), "G");
    ++grains;
  }
  EXPECT_EQ(grains, 3u);
}

TEST(SnapshotIo, ExtendedXyzHeaderMatchesItsColumns) {
  std::ostringstream charged;
  write_extxyz(charged, three_grains(true), info());
  check_extxyz(charged.str(), 12);
  std::ostringstream plain;
  write_extxyz(plain, three_grains(false), info());
  check_extxyz(plain.str(), 9);
}

TEST(SnapshotIo, ExtendedXyzCarriesNetCharge) {
  std::ostringstream out;
  write_extxyz(out, three_grains(true), info());
  EXPECT_NE(out.str().find(" -39.5 -40 0.5\n"), std::string::npos) << out.str();
}

}  // namespace
}  // namespace grainstorm::analysis
