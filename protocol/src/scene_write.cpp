// Core Scene -> JSON: the completed scene, every key spelled out, so that what ran is on record and
// parse_scene(to_json(s)) gives s back. Optional values that are unset (lid, dt, histogram_range)
// are omitted rather than written as null, so the output is itself a valid scene.
#include <cstdint>

#include "enum_names.hpp"
#include "grainstorm/cost_model.hpp"
#include "grainstorm/protocol/scene_json.hpp"
#include "grainstorm/resolution.hpp"

namespace grainstorm::protocol {

namespace {

using nlohmann::json;

json box_json(const Box& box) {
  json j{{"x", box.x}, {"y", box.y}, {"sides", to_name(box.sides, kSidesNames)}};
  if (box.lid) j["lid"] = *box.lid;
  return j;
}

json initial_json(const std::vector<InitialGrain>& grains) {
  json list = json::array();
  for (const InitialGrain& g : grains) {
    list.push_back({{"pos", g.pos},
                    {"vel", g.vel},
                    {"diameter", g.diameter},
                    {"top", g.top},
                    {"bottom", g.bottom}});
  }
  return list;
}

// Explicit grains stay explicit; generated ones are described by their count.
json grains_json(const Grains& grains) {
  json j{{"polydispersity", grains.polydispersity}};
  if (grains.initial.empty()) {
    j["count"] = grains.count;
  } else {
    j["initial"] = initial_json(grains.initial);
  }
  return j;
}

json contact_json(const Contact& c) {
  return {{"model", to_name(c.model, kContactModelNames)},
          {"restitution", c.restitution},
          {"stiffness", c.stiffness},
          {"clamp", c.clamp}};
}

json effects_json(const Effects& e) {
  json j = json::object();
  if (e.gravity) j["gravity"] = {{"g", e.gravity->g}};
  if (e.splash_floor) j["splash_floor"] = {{"v0", e.splash_floor->v0}};
  if (e.vibrating_floor) {
    j["vibrating_floor"] = {{"amplitude", e.vibrating_floor->amplitude},
                            {"frequency", e.vibrating_floor->frequency}};
  }
  if (e.field) j["field"] = {{"levitation_charge", e.field->levitation_charge}};
  if (e.charging) j["charging"] = {{"rule", to_name(e.charging->rule, kChargeRuleNames)}};
  if (e.levitation_removal) {
    j["levitation_removal"] = {{"reentry", to_name(e.levitation_removal->reentry, kReentryNames)}};
  }
  return j;
}

json run_json(const Run& run) {
  json j{{"steps", run.steps},
         {"warmup_steps", run.warmup_steps},
         {"skin", run.skin},
         {"threads", run.threads}};
  // An accuracy target stands for the resolution it chooses (derived.resolution says which).
  if (run.accuracy) {
    j["accuracy"] = *run.accuracy;
  } else {
    j["steps_per_contact"] = run.steps_per_contact;
  }
  if (run.dt) j["dt"] = *run.dt;
  if (const auto& p = run.until_plateau) {
    j["until"] = {{"plateau",
                   {{"metric", to_name(p->metric, kPlateauMetricNames)},
                    {"tolerance", p->tolerance},
                    {"sustain", p->sustain},
                    {"min_frames", p->min_frames},
                    {"warmup_fraction", p->warmup_fraction}}}};
  }
  return j;
}

json output_json(const Output& out) {
  json j{{"every", out.every},
         {"levitation_window", out.levitation_window},
         {"histogram_bins", out.histogram_bins},
         {"profile_slice", out.profile_slice},
         {"profile_height", out.profile_height}};
  if (out.histogram_range) j["histogram_range"] = *out.histogram_range;
  if (out.trajectory) {
    j["trajectory"] = {{"every", out.trajectory->every},
                       {"format", to_name(out.trajectory->format, kTrajectoryFormatNames)}};
  }
  return j;
}

// What run.accuracy chose, and the errors it predicts for the contact integration.
json resolution_json(const Scene& scene) {
  const ResolutionChoice c = choose_resolution(scene.contact, *scene.run.accuracy);
  return {{"target", c.target},
          {"steps_per_contact", c.steps_per_contact},
          {"restitution_error", c.restitution_error},
          {"overlap_error", c.overlap_error}};
}

json derived_json(const Scene& scene) {
  const Derived d = derive(scene);
  const CostEstimate cost = estimate_cost(scene);
  json j{{"dt", d.dt},
         {"contact_duration", d.contact_duration},
         {"layers", d.layers},
         {"max_diameter", d.max_diameter},
         {"steps", scene.run.steps},
         {"particle_steps", scene.grains.count * scene.run.steps},
         {"estimated_wall_seconds", cost.wall_seconds},
         {"estimated_particle_steps_per_second", cost.particle_steps_per_second}};
  if (scene.run.accuracy) j["resolution"] = resolution_json(scene);
  return j;
}

}  // namespace

nlohmann::json to_json(const Scene& scene) {
  return {{"version", scene.version},
          {"name", scene.name},
          {"seed", scene.seed},
          {"box", box_json(scene.box)},
          {"grains", grains_json(scene.grains)},
          {"contact", contact_json(scene.contact)},
          {"effects", effects_json(scene.effects)},
          {"run", run_json(scene.run)},
          {"output", output_json(scene.output)}};
}

nlohmann::json describe(const Scene& scene) {
  nlohmann::json j = to_json(scene);
  j["derived"] = derived_json(scene);
  return j;
}

}  // namespace grainstorm::protocol
