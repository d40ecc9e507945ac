// The public entry point of the core: build a Simulation from a Scene, advance it, observe it.
//
//   grainstorm::Simulation sim(scene);      // composes only the effects the scene names
//   MyObserver obs;                         // on_frame() every output.every steps
//   grainstorm::Summary s = sim.run(obs);   // or sim.advance(n) and sim.frame() by hand
//
// Same scene and seed give the same bits on one thread. Not thread-safe: one thread per Simulation.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "grainstorm/frame.hpp"
#include "grainstorm/scene.hpp"

namespace grainstorm {

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_frame(const Frame& frame) = 0;
  // Polled at every step boundary; returning true ends the run early (cancellation).
  virtual bool should_stop() { return false; }
};

// A copy of the grain state, for tests and snapshots (not for the hot path).
struct Snapshot {
  std::vector<std::array<double, 3>> pos;
  std::vector<std::array<double, 3>> vel;
  std::vector<double> diameter;
  std::vector<double> top;     // empty without charging
  std::vector<double> bottom;  // empty without charging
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

class Simulation {
 public:
  // Throws std::invalid_argument if check(scene) finds problems.
  explicit Simulation(const Scene& scene);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Runs scene.run.steps steps, calling observer.on_frame every output.every steps (and at the
  // end); stops early when observer.should_stop() returns true.
  Summary run(Observer& observer);

  void advance(std::int64_t steps);
  Frame frame();  // measures the current state (resets the max_overlap window)

  std::int64_t step() const;
  double time() const;
  double dt() const;
  const Scene& scene() const;
  Snapshot snapshot() const;
  ChargeLedger ledger() const;
  Energy energy() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace grainstorm
