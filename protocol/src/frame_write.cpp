// Frames and summaries as JSON. Dotted names of interfaces.md (charge.mean, profile.phi) are nested
// objects; keys of effects that were not simulated are left out, never written as null or zero.
#include "enum_names.hpp"
#include "grainstorm/protocol/frame_json.hpp"
#include "grainstorm/protocol/scene_json.hpp"

namespace grainstorm::protocol {

namespace {

using nlohmann::json;

json charge_json(const ChargeStats& charge) {
  return {{"mean", charge.mean},
          {"mean_abs", charge.mean_abs},
          {"histogram", {{"edges", charge.histogram.edges}, {"counts", charge.histogram.counts}}}};
}

json estimate_json(const Estimate& e) {
  return {{"mean", e.mean}, {"stderr", e.std_error}, {"samples", e.samples}};
}

json averages_json(const Summary& s) {
  json phi = json::array();
  for (const Estimate& e : s.phi) phi.push_back(estimate_json(e));
  json j{{"levitated", estimate_json(s.levitated)},
         {"collision_rate", estimate_json(s.collision_rate)},
         {"phi", phi}};
  if (s.mean_abs_charge) j["mean_abs_charge"] = estimate_json(*s.mean_abs_charge);
  if (s.mean_charge) j["mean_charge"] = estimate_json(*s.mean_charge);
  return j;
}

json plateau_json(const PlateauReport& p, const Plateau& rule) {
  return {{"metric", to_name(rule.metric, kPlateauMetricNames)},
          {"reached", p.reached},
          {"mean", p.mean},
          {"drift", estimate_json(p.drift)}};
}

// The longest number nlohmann writes, with its separator: -1.2345678901234567e-308, or an int64.
constexpr std::int64_t kNumberBytes = 25;
// The scalars of a frame and every key, with room to spare.
constexpr std::int64_t kFixedBytes = 40 * kNumberBytes;

}  // namespace

std::int64_t frame_bytes_bound(const Scene& scene) {
  const auto slices = static_cast<std::int64_t>(profile_slices(scene.output));
  const std::int64_t bins = scene.effects.charging ? scene.output.histogram_bins : 0;
  return kFixedBytes + kNumberBytes * (slices + 2 * bins + 1);
}

std::int64_t frame_count_bound(const Scene& scene) {
  return scene.run.steps / scene.output.every + 1;
}

nlohmann::json to_json(const Frame& frame) {
  json j{{"seq", frame.seq},
         {"step", frame.step},
         {"time", frame.time},
         {"grains", frame.grains},
         {"waiting", frame.waiting},
         {"levitated", frame.levitated},
         {"collisions", frame.collisions},
         {"floor_hits", frame.floor_hits},
         {"max_overlap", frame.max_overlap},
         {"kinetic_energy", frame.kinetic_energy},
         {"bed_height", frame.bed_height},
         {"profile", {{"phi", frame.phi}}}};
  if (frame.charge) j["charge"] = charge_json(*frame.charge);
  if (frame.removed) j["removed"] = *frame.removed;
  if (frame.growing) j["growing"] = *frame.growing;
  return j;
}

nlohmann::json to_json(const Summary& summary, const Scene& scene) {
  json j{{"scene", to_json(scene)},
         {"steps", summary.steps},
         {"time", summary.time},
         {"wall_seconds", summary.wall_seconds},
         {"particle_steps_per_second", summary.particle_steps_per_second},
         {"stopped", summary.stopped},
         {"measured_from", summary.measured_from},
         {"contact_model", summary.contact_model},
         {"effects", summary.effects},
         {"frames", summary.frames},
         {"averages", averages_json(summary)},
         {"last", to_json(summary.last)}};
  if (summary.plateau && scene.run.until_plateau) {
    j["plateau"] = plateau_json(*summary.plateau, *scene.run.until_plateau);
  }
  return j;
}

}  // namespace grainstorm::protocol
