#include "effect_registry.hpp"

#include <algorithm>
#include <string>
#include <string_view>

namespace grainstorm {

// Each effect's factory, defined in its own file under effects/.
std::unique_ptr<Effect> make_gravity(const Scene& scene, World& w);
std::unique_ptr<Effect> make_field(const Scene& scene, World& w);
std::unique_ptr<Effect> make_splash_floor(const Scene& scene, World& w);
std::unique_ptr<Effect> make_vibrating_floor(const Scene& scene, World& w);
std::unique_ptr<Effect> make_floor_wall(const Scene& scene, World& w);
std::unique_ptr<Effect> make_side_walls(const Scene& scene, World& w);
std::unique_ptr<Effect> make_lid(const Scene& scene, World& w);
std::unique_ptr<Effect> make_levitation_removal(const Scene& scene, World& w);

namespace {

const EffectStyle kStyles[] = {
    {.name = "gravity",
     .present = [](const Scene& s) { return s.effects.gravity.has_value(); },
     .build = make_gravity,
     .stores = &Energy::gravitational},
    {.name = "charging", .present = [](const Scene& s) { return s.effects.charging.has_value(); }},
    {.name = "field",
     .present = [](const Scene& s) { return s.effects.field.has_value(); },
     .build = make_field,
     .needs = {"charging"}},
    {.name = "splash_floor",
     .present = [](const Scene& s) { return s.effects.splash_floor.has_value(); },
     .build = make_splash_floor},
    {.name = "vibrating_floor",
     .present = [](const Scene& s) { return s.effects.vibrating_floor.has_value(); },
     .build = make_vibrating_floor,
     .excludes = "splash_floor",
     .stores = &Energy::elastic},
    {.name = "floor_wall",  // the plain floor, where no other floor is named
     .present =
         [](const Scene& s) { return !s.effects.splash_floor && !s.effects.vibrating_floor; },
     .build = make_floor_wall,
     .stores = &Energy::elastic},
    {.name = "side_walls",
     .present = [](const Scene& s) { return s.box.sides == Sides::walls; },
     .build = make_side_walls,
     .stores = &Energy::elastic},
    {.name = "lid",
     .present = [](const Scene& s) { return s.box.lid.has_value(); },
     .build = make_lid,
     .stores = &Energy::elastic},
    {.name = "levitation_removal",
     .present = [](const Scene& s) { return s.effects.levitation_removal.has_value(); },
     .build = make_levitation_removal,
     .needs = {"field", "charging"},
     .counts_contacts = true},
};

bool present(const Scene& scene, EffectTable styles, const char* name) {
  const auto style = std::find_if(styles.begin(), styles.end(), [&](const EffectStyle& s) {
    return std::string_view(s.name) == name;
  });
  return style != styles.end() && style->present(scene);
}

// "effects.a and effects.b" for the names of `needs` that the scene lacks, or "".
std::string missing(const Scene& scene, EffectTable styles, const EffectStyle& style) {
  std::string names;
  bool lacks = false;
  for (const char* need : style.needs) {
    if (need == nullptr) continue;
    names += std::string(names.empty() ? "" : " and ") + "effects." + need;
    lacks = lacks || !present(scene, styles, need);
  }
  return lacks ? names : "";
}

}  // namespace

EffectTable effect_styles() {
  return kStyles;
}

std::vector<std::string> active_effects(const Scene& scene) {
  std::vector<std::string> names;
  for (const auto& style : effect_styles()) {
    if (style.present(scene)) names.emplace_back(style.name);
  }
  return names;
}

std::vector<ComposedEffect> compose_effects(const Scene& scene, World& world, EffectTable styles) {
  std::vector<ComposedEffect> effects;
  for (const auto& style : styles) {
    if (style.present(scene) && style.build) {
      effects.push_back({style.name, style.stores, style.build(scene, world)});
    }
  }
  return effects;
}

bool needs_contact_counts(const Scene& scene, EffectTable styles) {
  return std::any_of(styles.begin(), styles.end(), [&](const EffectStyle& style) {
    return style.counts_contacts && style.present(scene);
  });
}

void check_effects(const Scene& scene, std::vector<SceneProblem>& out, EffectTable styles) {
  for (const auto& style : styles) {
    if (!style.present(scene)) continue;
    const std::string path = std::string("/effects/") + style.name;
    if (const std::string lacking = missing(scene, styles, style); !lacking.empty()) {
      out.push_back({path, "requires " + lacking});
    }
    if (style.excludes && present(scene, styles, style.excludes)) {
      out.push_back({path, std::string("cannot be combined with effects.") + style.excludes});
    }
  }
}

void add_stored_energy(const std::vector<ComposedEffect>& effects, const World& world, Energy& e) {
  for (const auto& c : effects) {
    if (c.stores) e.*c.stores += c.effect->potential_energy(world);
  }
}

}  // namespace grainstorm
