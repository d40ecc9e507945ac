// The public entry point of the core: build a Simulation from a Scene, advance it, observe it.
//
//   grainstorm::Simulation sim(scene);      // composes only the effects the scene names
//   MyObserver obs;                         // on_frame() every output.every steps
//   grainstorm::Summary s = sim.run(obs);   // or sim.advance(n) and sim.frame() by hand
//
// sim.checkpoint() at any step boundary (from Observer::at_step inside run()) holds the whole
// state; Simulation(scene, checkpoint) goes on from it, and its run() gives the frames and summary
// of the run that never stopped, bit for bit (grainstorm/checkpoint.hpp).
//
// Same scene and seed give the same bits on one thread. Not thread-safe: one thread per Simulation.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "grainstorm/checkpoint.hpp"
#include "grainstorm/frame.hpp"
#include "grainstorm/scene.hpp"

namespace grainstorm {

class Simulation;

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_frame(const Frame& frame) = 0;
  // Called at every step boundary of run(), before should_stop(): the place to take a
  // checkpoint() (the simulation is between two steps, with every frame due so far delivered).
  virtual void at_step(const Simulation&) {}
  // Polled at every step boundary; returning true ends the run early (cancellation).
  virtual bool should_stop() { return false; }
};

// A copy of the grains in the box, for tests, snapshots and trajectories (not for the hot path),
// in the order of their stable ids (index in grains.initial or lattice order), so that grain k of
// one snapshot is grain k of the next while no grain waits outside the box.
struct Snapshot {
  std::vector<std::uint32_t> id;
  std::vector<std::array<double, 3>> pos;
  std::vector<std::array<double, 3>> vel;
  std::vector<double> diameter;
  std::vector<double> top;     // empty without charging
  std::vector<double> bottom;  // empty without charging
  std::vector<int> contacts;   // grains each one overlaps (walls not counted)
};

// Exact charge bookkeeping (charges are fixed point, kChargeScale units per q0), so conservation
// under `share` can be checked to the last bit: total == initial + floor + removal at all times.
struct ChargeLedger {
  std::int64_t initial = 0;
  std::int64_t total = 0;
  std::int64_t floor = 0;    // change from floor neutralizations
  std::int64_t removal = 0;  // change from levitation removals
};
inline constexpr std::int64_t kChargeScale = std::int64_t{1} << 24;

struct Energy {
  double kinetic = 0.0;
  double gravitational = 0.0;  // m g z, zero without gravity
  double elastic = 0.0;        // stored in open contacts (grain pairs and walls)
  double total() const { return kinetic + gravitational + elastic; }
};

// A run that went numerically wrong: a non-finite position or velocity, an overlap no contact law
// can mean (beyond half the smallest diameter), or a grain that left the domain. Thrown by
// Simulation (construction, advance, run, frame) instead of carrying on silently; the state is
// then unusable. `grain` is the grain's stable id (its index in grains.initial or lattice order),
// -1 when no single grain is to blame. The state is checked every kGuardInterval steps and at
// every frame, so `step` is at most that many steps after the fault.
class SimulationFailure : public std::runtime_error {
 public:
  enum class Kind { non_finite, overlap, escaped };
  SimulationFailure(Kind kind, std::int64_t step, std::int64_t grain, const std::string& detail);
  Kind kind() const { return kind_; }
  std::int64_t step() const { return step_; }
  std::int64_t grain() const { return grain_; }

 private:
  Kind kind_;
  std::int64_t step_;
  std::int64_t grain_;
};
inline constexpr std::int64_t kGuardInterval = 100;
const char* to_string(SimulationFailure::Kind kind);

class Simulation {
 public:
  // Throws std::invalid_argument if check(scene) finds problems, SimulationFailure if the initial
  // state is already broken (e.g. coincident grains).
  explicit Simulation(const Scene& scene);
  // Goes on from `checkpoint`, taken of this scene: every field but run.steps must be the
  // checkpoint's, and run.steps at least its step (a longer one extends a finished run). Throws
  // CheckpointError when the checkpoint is damaged, of another format version or another scene.
  Simulation(const Scene& scene, std::string_view checkpoint);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Runs to scene.run.steps, calling observer.on_frame every output.every steps (and at the
  // end); stops early when observer.should_stop() returns true, or with run.until.plateau at the
  // frame where the plateau is reached. A second call (after a stop, or on a Simulation resumed
  // from a checkpoint) goes on with the same run: the summary is of the whole run.
  Summary run(Observer& observer);

  // The complete state at this step boundary, in the format of grainstorm/checkpoint.hpp.
  std::string checkpoint() const;

  void advance(std::int64_t steps);
  Frame frame();  // measures the current state (resets the max_overlap window)

  std::int64_t step() const;
  double time() const;
  double dt() const;
  const Scene& scene() const;
  Snapshot snapshot() const;
  ChargeLedger ledger() const;
  Energy energy() const;
  // Neighbour-list builds so far (performance diagnostics: steps per build).
  std::int64_t neighbor_builds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace grainstorm
