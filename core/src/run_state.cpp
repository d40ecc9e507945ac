#include "run_state.hpp"

#include <utility>

namespace grainstorm {

namespace {

void save_frame(StateWriter& out, const Frame& f) {
  out.put(f.seq, f.step, f.time, f.grains, f.waiting, f.charge.has_value());
  if (f.charge) {
    out.put(f.charge->mean, f.charge->mean_abs, f.charge->histogram.edges,
            f.charge->histogram.counts);
  }
  out.put(f.levitated, f.collisions, f.floor_hits, f.removed, f.growing, f.max_overlap);
  out.put(f.kinetic_energy, f.bed_height, f.phi);
}

void load_frame(StateReader& in, Frame& f) {
  bool charged = false;
  in.get(f.seq, f.step, f.time, f.grains, f.waiting, charged);
  f.charge.reset();
  if (charged) {
    ChargeStats& c = f.charge.emplace();
    in.get(c.mean, c.mean_abs, c.histogram.edges, c.histogram.counts);
  }
  in.get(f.levitated, f.collisions, f.floor_hits, f.removed, f.growing, f.max_overlap);
  in.get(f.kinetic_energy, f.bed_height, f.phi);
}

}  // namespace

RunState::RunState(const Scene& scene, std::int64_t first, Frame start)
    : first_step(first), previous(std::move(start)) {
  if (scene.run.until_plateau) watch.emplace(*scene.run.until_plateau, scene.run.warmup_steps);
}

void RunState::add(Frame frame, std::int64_t warmup_steps) {
  if (frame.step > warmup_steps) averages.add(frame, previous);
  if (watch) on_plateau = watch->add(frame);
  previous = std::move(frame);
}

void RunState::save(StateWriter& out) const {
  out.put(first_step, on_plateau, wall_seconds);
  averages.save(out);
  if (watch) watch->save(out);
  save_frame(out, previous);
}

void RunState::load(StateReader& in) {
  in.get(first_step, on_plateau, wall_seconds);
  averages.load(in);
  if (watch) watch->load(in);
  load_frame(in, previous);
}

}  // namespace grainstorm
