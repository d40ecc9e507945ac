// The registry of effect styles, in the order they act within a step. Like LAMMPS' styles, each
// entry names a unit, says when a scene asks for it and how to build it; a style the scene does not
// name is never constructed.
#include <iterator>

#include "effect.hpp"
#include "effects/factories.hpp"

namespace grainstorm {

namespace {

struct EffectStyle {
  const char* name;
  bool (*present)(const Scene&);
  // nullptr: the effect lives inside the pair loop (charging) and needs no per-step hook.
  std::unique_ptr<Effect> (*build)(const Scene&, World&);
};

const EffectStyle kStyles[] = {
    {"gravity", [](const Scene& s) { return s.effects.gravity.has_value(); },
     [](const Scene& s, World&) { return make_gravity(*s.effects.gravity); }},
    {"charging", [](const Scene& s) { return s.effects.charging.has_value(); }, nullptr},
    {"field", [](const Scene& s) { return s.effects.field.has_value(); },
     [](const Scene& s, World&) { return make_field(*s.effects.field); }},
    {"splash_floor", [](const Scene& s) { return s.effects.splash_floor.has_value(); },
     [](const Scene& s, World&) { return make_splash_floor(*s.effects.splash_floor); }},
    {"vibrating_floor", [](const Scene& s) { return s.effects.vibrating_floor.has_value(); },
     make_vibrating_floor},
    {"floor_wall",
     [](const Scene& s) { return !s.effects.splash_floor && !s.effects.vibrating_floor; },
     make_floor_wall},
    {"side_walls", [](const Scene& s) { return s.box.sides == Sides::walls; }, make_side_walls},
    {"lid", [](const Scene& s) { return s.box.lid.has_value(); }, make_lid},
    {"levitation_removal", [](const Scene& s) { return s.effects.levitation_removal.has_value(); },
     make_levitation_removal},
};

}  // namespace

std::vector<std::string> active_effects(const Scene& scene) {
  std::vector<std::string> names;
  for (const auto& style : kStyles) {
    if (style.present(scene)) names.emplace_back(style.name);
  }
  return names;
}

std::vector<ComposedEffect> compose_effects(const Scene& scene, World& world) {
  std::vector<ComposedEffect> effects;
  for (const auto& style : kStyles) {
    if (style.present(scene) && style.build) {
      effects.push_back({style.name, style.build(scene, world)});
    }
  }
  return effects;
}

bool needs_contact_counts(const Scene& scene) {
  return scene.effects.levitation_removal.has_value();
}

}  // namespace grainstorm
