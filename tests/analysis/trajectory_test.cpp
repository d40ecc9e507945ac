// Trajectories and snapshots, read back by readers that share no code with ours (python3-gsd's
// gsd.hoomd, a LAMMPS dump parser, python3-vtk9's vtkXMLPolyDataReader, ASE, ParaView) and
// compared with Simulation::snapshot() at the same steps: tests/analysis/read_back.py.
#include "grainstorm/analysis/trajectory.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "grainstorm/analysis/snapshot_io.hpp"
#include "grainstorm/protocol/scene_json.hpp"

namespace grainstorm::analysis {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A charged, agitated bed: charges, contacts and removals in every frame.
Scene bed(TrajectoryFormat format) {
  Scene s = protocol::parse_scene(json::parse(R"({
    "name": "trajectory", "grains": {"count": 60},
    "effects": {"gravity": {}, "vibrating_floor": {}, "field": {"levitation_charge": 5},
                "charging": {}, "levitation_removal": {}},
    "run": {"steps": 1100}, "output": {"every": 100, "trajectory": {"every": 300}}})"));
  s.output.trajectory->format = format;
  return s;
}

json snapshot_json(const Simulation& sim) {
  const Snapshot g = sim.snapshot();
  return {{"step", sim.step()}, {"time", sim.time()}, {"id", g.id},
          {"pos", g.pos},       {"vel", g.vel},       {"diameter", g.diameter},
          {"top", g.top},       {"bottom", g.bottom}, {"contacts", g.contacts}};
}

// Records the trajectory, and the snapshots it should hold; stops at `stop_at`, keeping the
// checkpoint taken at `checkpoint_at`.
class Recording : public Observer {
 public:
  Recording(TrajectoryRecorder& recorder, json& frames) : recorder_(recorder), frames_(frames) {}
  void on_frame(const Frame&) override {}
  void at_step(const Simulation& sim) override {
    recorder_.record(sim);
    if (sim.step() % 300 == 0) frames_.push_back(snapshot_json(sim));
    if (sim.step() == checkpoint_at) checkpoint = sim.checkpoint();
    stopping_ = sim.step() == stop_at;
  }
  bool should_stop() override { return stopping_; }

  std::int64_t checkpoint_at = -1;
  std::int64_t stop_at = -1;
  std::string checkpoint;

 private:
  TrajectoryRecorder& recorder_;
  json& frames_;
  bool stopping_ = false;
};

class TrajectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("grainstorm-trajectory-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path path(const std::string& name) const { return dir_ / name; }

  // Runs the whole scene, writing `file`; the reference of what it should hold.
  json full_run(const Scene& scene, const fs::path& file) {
    Simulation sim(scene);
    TrajectoryRecorder recorder(scene, open_trajectory(scene.output.trajectory->format, file, {}));
    json frames = json::array();
    Recording observer(recorder, frames);
    sim.run(observer);
    recorder.record(sim, true);
    frames.push_back(snapshot_json(sim));
    return reference(scene, frames);
  }

  static json reference(const Scene& scene, const json& frames) {
    return {{"box", {scene.box.x, scene.box.y, scene.output.profile_height}}, {"frames", frames}};
  }

  // read_back.py's verdict: empty when it matched, else what it printed.
  std::string read_back(const std::string& mode, const fs::path& file, const json& ref) {
    const fs::path ref_file = path("reference.json");
    std::ofstream(ref_file) << ref.dump();
    const std::string command = std::string(mode.starts_with("paraview") ? PVBATCH : PYTHON3) +
                                " " + READ_BACK + " " + mode + " " + file.string() + " " +
                                ref_file.string() + " 2>&1";
    std::FILE* pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr) return "cannot start " + command;
    std::string out;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
    const int status = ::pclose(pipe);
    return status == 0 && out.find("equal to the snapshots") != std::string::npos
               ? ""
               : command + "\n" + out;
  }

  fs::path dir_;
};

TEST_F(TrajectoryTest, GsdReadsBackEqualToTheSnapshots) {
  const Scene scene = bed(TrajectoryFormat::gsd);
  const json ref = full_run(scene, path("run.gsd"));
  ASSERT_EQ(ref["frames"].size(), 5u);  // steps 0, 300, 600, 900 and the last, 1100
  EXPECT_EQ(read_back("gsd", path("run.gsd"), ref), "");
}

// ParaView's Python (python3-paraview) conflicts with python3-vtk9 in Debian 12: the ParaView
// tests run where it is installed instead.
bool paraview_python() {
  return fs::exists(PVBATCH) && fs::exists("/usr/lib/python3/dist-packages/paraview/simple.py");
}

// ParaView 5.11 reads no GSD; scripts/paraview/grainstorm_gsd_reader.py is its reader.
TEST_F(TrajectoryTest, ParaViewOpensTheGsdTrajectoryWithTheProjectsReader) {
  if (!paraview_python()) GTEST_SKIP() << "no ParaView Python (python3-paraview)";
  const Scene scene = bed(TrajectoryFormat::gsd);
  const json ref = full_run(scene, path("run.gsd"));
  EXPECT_EQ(read_back("paraview-gsd", path("run.gsd"), ref), "");
}

TEST_F(TrajectoryTest, LammpsDumpReadsBackEqualToTheSnapshots) {
  const Scene scene = bed(TrajectoryFormat::lammps);
  const json ref = full_run(scene, path("run.lammpstrj"));
  EXPECT_EQ(read_back("lammps", path("run.lammpstrj"), ref), "");
}

// A run stopped at step 700 that goes on from its checkpoint at 300 (the frame of 600 was written
// after it, and is dropped) holds what the uninterrupted run holds.
TEST_F(TrajectoryTest, ARunThatGoesOnFromACheckpointHoldsTheFramesOfTheWholeRun) {
  for (const auto& [format, mode] :
       {std::pair{TrajectoryFormat::gsd, "gsd"}, std::pair{TrajectoryFormat::lammps, "lammps"}}) {
    const Scene scene = bed(format);
    const json whole = full_run(scene, path("whole"));
    const fs::path file = path(std::string("resumed.") + mode);
    std::string checkpoint;
    {
      Simulation sim(scene);
      TrajectoryRecorder recorder(scene, open_trajectory(format, file, {}));
      json ignored = json::array();
      Recording observer(recorder, ignored);
      observer.checkpoint_at = 300;
      observer.stop_at = 700;
      EXPECT_TRUE(sim.run(observer).stopped);
      checkpoint = observer.checkpoint;
    }
    Simulation sim(scene, checkpoint);
    TrajectoryRecorder recorder(scene, open_trajectory(format, file, 300));
    json ignored = json::array();
    Recording observer(recorder, ignored);
    sim.run(observer);
    recorder.record(sim, true);
    EXPECT_EQ(read_back(mode, file, whole), "") << mode;
  }
}

TEST_F(TrajectoryTest, AFileThisProgramDidNotWriteIsRefused) {
  std::ofstream(path("foreign")) << "ITEM: TIMESTEP\n0\n";
  EXPECT_THROW(open_trajectory(TrajectoryFormat::lammps, path("foreign"), 0), std::runtime_error);
  EXPECT_THROW(open_trajectory(TrajectoryFormat::gsd, path("foreign"), 0), std::runtime_error);
}

// The final snapshot as .vtp and extended XYZ: every array loads with the default readers.
TEST_F(TrajectoryTest, SnapshotsLoadEveryArrayWithTheDefaultReaders) {
  const Scene scene = bed(TrajectoryFormat::gsd);
  const json ref = full_run(scene, path("run.gsd"));
  Simulation sim(scene);
  sim.advance(scene.run.steps);
  const SnapshotInfo info{scene.name, sim.time(), scene.box, scene.output.profile_height};
  const json last = reference(scene, json::array({snapshot_json(sim)}));
  std::ofstream vtp(path("last.vtp"));
  write_vtp(vtp, sim.snapshot(), info);
  vtp.close();
  std::ofstream xyz(path("last.xyz"));
  write_extxyz(xyz, sim.snapshot(), info);
  xyz.close();
  EXPECT_EQ(read_back("vtp", path("last.vtp"), last), "");
  EXPECT_EQ(read_back("extxyz", path("last.xyz"), last), "");
  if (paraview_python()) {
    EXPECT_EQ(read_back("paraview", path("last.vtp"), last), "");
  }
}

}  // namespace
}  // namespace grainstorm::analysis
