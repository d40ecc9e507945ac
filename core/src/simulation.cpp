#include "grainstorm/simulation.hpp"

#include <chrono>
#include <optional>
#include <stdexcept>
#include <utility>

#include "effect_registry.hpp"
#include "forces.hpp"
#include "frame_meter.hpp"
#include "initial_state.hpp"
#include "pair_forces.hpp"
#include "plateau_watch.hpp"
#include "run_averages.hpp"
#include "stability_guard.hpp"
#include "verlet.hpp"

namespace grainstorm {

namespace {
std::string describe_problems(const std::vector<SceneProblem>& problems) {
  std::string text = "invalid scene:";
  for (const auto& p : problems) text += " " + p.path + ": " + p.reason + ";";
  return text;
}

const Scene& checked(const Scene& scene) {
  const auto problems = check(scene);
  if (!problems.empty()) throw std::invalid_argument(describe_problems(problems));
  return scene;
}
}  // namespace

struct Simulation::Impl {
  explicit Impl(const Scene& s)
      : scene(checked(s)),
        world(scene, derive(scene)),
        pairs(make_pair_forces(scene, needs_contact_counts(scene))) {
    place_initial_grains(world);
    effects = compose_effects(scene, world);
    compute_forces(world, *pairs, effects);
    guard.emplace(world).check(world);
  }

  // The step's first half kick and the drift in one pass; the forces are used up here, so they
  // are cleared in the same pass for the force computation that follows. With `closing`, the
  // previous step's closing half kick comes first in the same pass.
  void kick_drift(bool closing, double half_dt, double dt) {
    GrainState& g = world.grains;
    world.team.parallel_chunks(g.active, [&](int, std::int64_t begin, std::int64_t end) {
      kick_drift_grains(g, closing, half_dt, dt, begin, end);
    });
  }

  void kick(double half_dt) {
    GrainState& g = world.grains;
    world.team.parallel_chunks(g.active, [&](int, std::int64_t begin, std::int64_t end) {
      kick_grains(g, half_dt, begin, end);
    });
  }

  // Velocity Verlet: half kick, drift, boundaries, forces at the new positions, half kick. The
  // closing half kick and the next step's first use the same forces, so where nobody looks at
  // the velocities in between (`may_defer`: no frame follows, and no guard check is due) the
  // closing one is put off and done in the next step's pass: one pass over the grains fewer, the
  // same bits. end_step effects run with the kick still put off (see Effect::end_step).
  void step_once(bool may_defer) {
    const double dt = world.dt;
    kick_drift(std::exchange(kick_pending, false), 0.5 * dt, dt);
    ++world.step;
    world.time = static_cast<double>(world.step) * dt;
    for (auto& e : effects) e.effect->after_drift(world);
    compute_forces(world, *pairs, effects);
    kick_pending = may_defer && !guard->due(world.step);
    if (!kick_pending) kick(0.5 * dt);
    for (auto& e : effects) e.effect->end_step(world);
    guard->after_step(world);
  }

  // Applies a put-off closing kick, so that the state is that of a whole step.
  void settle() {
    if (kick_pending) kick(0.5 * world.dt);
    kick_pending = false;
  }

  Scene scene;
  World world;
  std::unique_ptr<PairForces> pairs;
  std::vector<ComposedEffect> effects;
  std::int64_t next_seq = 0;
  bool kick_pending = false;            // the last step's closing half kick is not applied yet
  std::optional<StabilityGuard> guard;  // needs the placed grains
};

Simulation::Simulation(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
Simulation::~Simulation() = default;

void Simulation::advance(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) impl_->step_once(s + 1 < steps);
  impl_->settle();
}

Frame Simulation::frame() {
  impl_->guard->check(impl_->world);  // before measuring resets the overlap window
  Frame f = measure_frame(impl_->world, impl_->next_seq++);
  StabilityGuard::check_frame(f);
  return f;
}

Summary Simulation::run(Observer& observer) {
  const Scene& s = impl_->scene;
  const auto started = std::chrono::steady_clock::now();
  const std::int64_t first_step = step();
  RunAverages averages;
  std::optional<PlateauWatch> watch;
  if (s.run.until_plateau) watch.emplace(*s.run.until_plateau, s.run.warmup_steps);
  bool on_plateau = false;
  Summary summary;
  Frame previous = measure_frame(impl_->world, -1);
  impl_->world.max_overlap = previous.max_overlap;  // measuring must not reset the window
  while (step() < s.run.steps) {
    if (observer.should_stop()) {
      summary.stopped = true;
      impl_->settle();
      break;
    }
    const std::int64_t next = step() + 1;
    const bool frame_due = next % s.output.every == 0 || next == s.run.steps;
    impl_->step_once(!frame_due);
    if (!frame_due) continue;
    Frame f = frame();
    if (f.step > s.run.warmup_steps) averages.add(f, previous);
    if (watch) on_plateau = watch->add(f);
    observer.on_frame(f);
    previous = std::move(f);
    if (on_plateau) break;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  summary.steps = step() - first_step;
  summary.time = time();
  summary.wall_seconds = wall;
  const double grain_steps = static_cast<double>(impl_->world.grains.size() * summary.steps);
  summary.particle_steps_per_second = wall > 0.0 ? grain_steps / wall : 0.0;
  summary.contact_model =
      s.contact.model == ContactModel::walton_braun ? "walton-braun" : "spring-dashpot";
  summary.effects = active_effects(s);
  summary.frames = impl_->next_seq;
  summary.last = previous;
  summary.measured_from = watch ? watch->measured_from() : s.run.warmup_steps;
  if (watch) summary.plateau = watch->report(on_plateau);
  averages.fill(summary, summary.measured_from);
  return summary;
}

std::int64_t Simulation::step() const {
  return impl_->world.step;
}
double Simulation::time() const {
  return impl_->world.time;
}
double Simulation::dt() const {
  return impl_->world.dt;
}
const Scene& Simulation::scene() const {
  return impl_->scene;
}

std::int64_t Simulation::neighbor_builds() const {
  return impl_->world.neighbors.builds();
}

Snapshot Simulation::snapshot() const {
  const GrainState& g = impl_->world.grains;
  Snapshot snap;
  for (std::int64_t i = 0; i < g.active; ++i) {
    snap.pos.push_back({g.x[i], g.y[i], g.z[i]});
    snap.vel.push_back({g.vx[i], g.vy[i], g.vz[i]});
    snap.diameter.push_back(2.0 * g.radius[i]);
    if (g.charged()) {
      snap.top.push_back(static_cast<double>(g.top[i]) / static_cast<double>(kChargeScale));
      snap.bottom.push_back(static_cast<double>(g.bottom[i]) / static_cast<double>(kChargeScale));
    }
  }
  return snap;
}

ChargeLedger Simulation::ledger() const {
  const World& w = impl_->world;
  ChargeLedger l = w.ledger;
  l.total = 0;
  if (w.grains.charged()) {
    // waiting grains count too: their charge is still in the system
    for (std::int64_t i = 0; i < w.grains.size(); ++i) l.total += w.grains.net_charge(i);
  }
  return l;
}

Energy Simulation::energy() const {
  const World& w = impl_->world;
  const GrainState& g = w.grains;
  Energy e;
  for (std::int64_t i = 0; i < g.active; ++i) {
    e.kinetic += 0.5 * g.mass[i] * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i]);
  }
  e.elastic = impl_->pairs->elastic_energy(w);
  add_stored_energy(impl_->effects, w, e);
  return e;
}

}  // namespace grainstorm
