// The LAMMPS text dump, as `dump custom` with `dump_modify time yes` writes it: per frame ITEM:
// TIME, TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS and ATOMS id type x y z vx vy vz diameter contacts
// [q top bottom]. Ids are the grains' ids + 1 (LAMMPS counts from 1); every grain is type 1.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "trajectory_formats.hpp"

namespace grainstorm::analysis {
namespace {

namespace fs = std::filesystem;

struct Kept {
  std::uintmax_t bytes = 0;  // where the first dropped frame starts
  std::optional<std::int64_t> last_step;
};

// The frames of an existing dump up to `through_step`: the file is cut where the first later
// frame starts, or a frame whose step was never written (a write cut short).
Kept scan(const fs::path& path, std::int64_t through_step) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read the trajectory " + path.string());
  Kept kept;
  std::string line;
  std::optional<std::uintmax_t> open_frame;  // where a frame not yet known to be kept starts
  bool first = true;
  for (std::uintmax_t at = 0; std::getline(in, line);
       at = static_cast<std::uintmax_t>(in.tellg())) {
    if (first && line != "ITEM: TIME") {
      throw std::runtime_error(path.string() + " is not a LAMMPS dump this program wrote");
    }
    first = false;
    if (line == "ITEM: TIME") open_frame = at;
    if (line != "ITEM: TIMESTEP") continue;
    std::int64_t step = 0;
    if (!(in >> step) || step > through_step) break;
    kept.last_step = step;
    open_frame.reset();
  }
  kept.bytes = open_frame ? *open_frame : fs::file_size(path);
  return kept;
}

class LammpsDump final : public TrajectoryFile {
 public:
  LammpsDump(const fs::path& path, std::optional<std::int64_t> through_step) : path_(path) {
    if (through_step && fs::exists(path)) {
      const Kept kept = scan(path, *through_step);
      fs::resize_file(path, kept.bytes);
      last_ = kept.last_step;
    }
    file_ = std::fopen(path.c_str(), last_ ? "ab" : "wb");
    if (file_ == nullptr) throw std::runtime_error("cannot write the trajectory " + path.string());
  }
  ~LammpsDump() override { std::fclose(file_); }
  LammpsDump(const LammpsDump&) = delete;
  LammpsDump& operator=(const LammpsDump&) = delete;

  void append(const TrajectoryFrame& f) override {
    std::ostringstream out;
    out.precision(std::numeric_limits<double>::max_digits10);
    const Snapshot& g = *f.grains;
    const bool charged = !g.top.empty();
    const char* side = f.periodic ? "pp" : "ff";
    out << "ITEM: TIME\n"
        << f.time << "\nITEM: TIMESTEP\n"
        << f.step << "\nITEM: NUMBER OF ATOMS\n"
        << g.pos.size() << "\nITEM: BOX BOUNDS " << side << ' ' << side << " ff\n"
        << "0 " << f.box[0] << "\n0 " << f.box[1] << "\n0 " << f.box[2] << '\n'
        << "ITEM: ATOMS id type x y z vx vy vz diameter contacts"
        << (charged ? " q top bottom\n" : "\n");
    for (std::size_t i = 0; i < g.pos.size(); ++i) {
      out << g.id[i] + 1 << " 1 " << g.pos[i][0] << ' ' << g.pos[i][1] << ' ' << g.pos[i][2] << ' '
          << g.vel[i][0] << ' ' << g.vel[i][1] << ' ' << g.vel[i][2] << ' ' << g.diameter[i] << ' '
          << g.contacts[i];
      if (charged) out << ' ' << g.top[i] + g.bottom[i] << ' ' << g.top[i] << ' ' << g.bottom[i];
      out << '\n';
    }
    const std::string text = out.str();
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0) {
      throw std::runtime_error("cannot write the trajectory " + path_.string());
    }
    last_ = f.step;
  }

  std::optional<std::int64_t> last_step() const override { return last_; }

  void sync() override {
    if (::fsync(::fileno(file_)) != 0) {
      throw std::system_error(errno, std::generic_category(), "fsync " + path_.string());
    }
  }

 private:
  fs::path path_;
  std::FILE* file_ = nullptr;
  std::optional<std::int64_t> last_;
};

}  // namespace

std::unique_ptr<TrajectoryFile> open_lammps_dump(const fs::path& path,
                                                 std::optional<std::int64_t> through_step) {
  return std::make_unique<LammpsDump>(path, through_step);
}

}  // namespace grainstorm::analysis
