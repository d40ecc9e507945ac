#include "grainstorm/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <utility>

#include "checkpoint_format.hpp"
#include "effect_registry.hpp"
#include "forces.hpp"
#include "frame_meter.hpp"
#include "initial_state.hpp"
#include "pair_forces.hpp"
#include "run_state.hpp"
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

  RunState& run_state() {
    if (!run) {
      Frame start = measure_frame(world, -1);
      world.max_overlap = start.max_overlap;  // measuring must not reset the window
      run.emplace(scene, world.step, std::move(start));
    }
    return *run;
  }

  // A checkpoint with room for its header, then the body: each part in turn, the effects by name
  // so that a checkpoint of other effects is refused even where the fingerprints collide.
  std::string save() const {
    StateWriter out(kCheckpointHeaderBytes);
    world.save(out);
    out.put(static_cast<std::uint64_t>(effects.size()));
    for (const auto& e : effects) {
      out.put(e.name);
      e.effect->save(out);
    }
    out.put(next_seq, kick_pending, run.has_value());
    if (run) run->save(out);
    return out.take();
  }

  void load(std::string_view body) {
    StateReader in(body);
    world.load(in);
    if (in.length(1) != effects.size()) throw CheckpointError("checkpoint has other effects");
    for (auto& e : effects) {
      std::string name;
      in.get(name);
      if (name != e.name) throw CheckpointError("checkpoint has other effects");
      e.effect->load(in);
    }
    bool running = false;
    in.get(next_seq, kick_pending, running);
    if (running) run_state().load(in);
    if (in.left() != 0) throw CheckpointError("checkpoint's state is longer than the scene's");
  }

  Scene scene;
  World world;
  std::unique_ptr<PairForces> pairs;
  std::vector<ComposedEffect> effects;
  std::int64_t next_seq = 0;
  bool kick_pending = false;            // the last step's closing half kick is not applied yet
  std::optional<StabilityGuard> guard;  // needs the placed grains
  std::optional<RunState> run;          // from the first run()
};

Simulation::Simulation(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}

// The scene is built as for a fresh run, which sets up everything a checkpoint does not hold
// (the stability guard's bounds, the effects, the team), and then takes the checkpoint's state.
Simulation::Simulation(const Scene& scene, std::string_view checkpoint) {
  const CheckpointInfo info = inspect_checkpoint(checkpoint);
  if (info.scene_fingerprint != scene_fingerprint(scene))
    throw CheckpointError("checkpoint is of another scene (only run.steps may differ)");
  if (info.step > scene.run.steps)
    throw CheckpointError("checkpoint is at step " + std::to_string(info.step) +
                          ", beyond run.steps " + std::to_string(scene.run.steps));
  impl_ = std::make_unique<Impl>(scene);
  impl_->load(checkpoint_body(checkpoint));
}

std::string Simulation::checkpoint() const {
  const Impl& m = *impl_;
  std::string checkpoint = m.save();
  seal_checkpoint({kCheckpointVersion, scene_fingerprint(m.scene), m.world.step, m.next_seq},
                  checkpoint);
  return checkpoint;
}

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
  RunState& r = impl_->run_state();
  Summary summary;
  while (step() < s.run.steps && !r.on_plateau) {
    observer.at_step(*this);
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
    observer.on_frame(f);
    r.add(std::move(f), s.run.warmup_steps);
  }
  r.wall_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const double wall = r.wall_seconds;
  summary.steps = step() - r.first_step;
  summary.time = time();
  summary.wall_seconds = wall;
  const double grain_steps = static_cast<double>(impl_->world.grains.size() * summary.steps);
  summary.particle_steps_per_second = wall > 0.0 ? grain_steps / wall : 0.0;
  summary.contact_model =
      s.contact.model == ContactModel::walton_braun ? "walton-braun" : "spring-dashpot";
  summary.effects = active_effects(s);
  summary.frames = impl_->next_seq;
  summary.last = r.previous;
  summary.measured_from = r.watch ? r.watch->measured_from() : s.run.warmup_steps;
  if (r.watch) summary.plateau = r.watch->report(r.on_plateau);
  r.averages.fill(summary, summary.measured_from);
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
  std::vector<int> contacts(static_cast<std::size_t>(g.active), 0);
  impl_->world.neighbors.for_each_pair(
      g, [&](std::int64_t i, std::int64_t j, double dx, double dy, double dz, double) {
        const double reach = g.radius[i] + g.radius[j];
        if (j < g.active && dx * dx + dy * dy + dz * dz < reach * reach) {
          ++contacts[static_cast<std::size_t>(i)];
          ++contacts[static_cast<std::size_t>(j)];
        }
      });
  std::vector<std::int64_t> order(static_cast<std::size_t>(g.active));
  std::iota(order.begin(), order.end(), std::int64_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::int64_t a, std::int64_t b) { return g.id[a] < g.id[b]; });
  // Between two steps the closing half kick may be put off (step_once): add it, as settle() would.
  const double half_dt = impl_->kick_pending ? 0.5 * impl_->world.dt : 0.0;
  const auto whole_velocity = [&](std::int64_t i) -> std::array<double, 3> {
    if (half_dt == 0.0) return {g.vx[i], g.vy[i], g.vz[i]};
    const double k = half_dt * g.inv_mass[i];
    return {g.vx[i] + k * g.fx[i], g.vy[i] + k * g.fy[i], g.vz[i] + k * g.fz[i]};
  };
  Snapshot snap;
  for (const std::int64_t i : order) {
    snap.id.push_back(g.id[i]);
    snap.pos.push_back({g.x[i], g.y[i], g.z[i]});
    snap.vel.push_back(whole_velocity(i));
    snap.diameter.push_back(2.0 * g.radius[i]);
    snap.contacts.push_back(contacts[static_cast<std::size_t>(i)]);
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
