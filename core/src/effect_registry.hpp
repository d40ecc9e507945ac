// The effect table: one row (EffectStyle) per effect, in the order the effects act within a step.
// Like LAMMPS' styles, a row names an effect and says all that the rest of the core needs to know
// of it: when a scene asks for it, how to build it, which effects it needs or excludes (reported
// by check() as validation errors), whether the pair loop must count contacts for it, and which
// energy it stores. A style the scene does not name is never constructed; a new effect is one
// file under effects/ and one row in effect_registry.cpp (docs/model.md, "Adding an effect").
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "effect.hpp"

namespace grainstorm {

struct EffectStyle {
  const char* name;  // also the scene's key: problems are reported at /effects/<name>
  bool (*present)(const Scene&);
  // nullptr: the effect lives inside the pair loop (charging) and has no per-step hook.
  std::unique_ptr<Effect> (*build)(const Scene&, World&) = nullptr;
  std::array<const char*, 2> needs = {};  // effects that must be present with it
  const char* excludes = nullptr;         // an effect that must not be
  bool counts_contacts = false;           // it reads World::contacts, filled by the pair loop
  double Energy::*stores = nullptr;       // where its potential_energy() goes; nullptr: none
};
using EffectTable = std::span<const EffectStyle>;

struct ComposedEffect {
  std::string name;
  double Energy::*stores;
  std::unique_ptr<Effect> effect;
};

// The core's effects.
EffectTable effect_styles();
// Builds, in acting order, exactly the effects of `styles` (and walls) that the scene names.
std::vector<ComposedEffect> compose_effects(const Scene& scene, World& world,
                                            EffectTable styles = effect_styles());
// Whether some effect the scene names needs per-grain contact counts from the pair loop.
bool needs_contact_counts(const Scene& scene, EffectTable styles = effect_styles());
// Each effect the scene names whose prerequisite is missing, or that is named with one it
// excludes.
void check_effects(const Scene& scene, std::vector<SceneProblem>& out,
                   EffectTable styles = effect_styles());
// Adds what each effect stores to the kind of energy its row names.
void add_stored_energy(const std::vector<ComposedEffect>& effects, const World& world, Energy& e);

}  // namespace grainstorm
