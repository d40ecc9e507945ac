// An effect is one physical ingredient of a scene (gravity, a floor, the field, ...). The scene
// composes only those it names (effect_registry.cpp); each acts through per-step hooks, one
// virtual call per effect per step, never per grain or pair.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "world.hpp"

namespace grainstorm {

class Effect {
 public:
  virtual ~Effect() = default;
  // After positions moved, before forces: kinematic boundaries (the splash floor).
  virtual void after_drift(World&) {}
  // Adds body and wall forces to grains.f*.
  virtual void add_forces(World&) {}
  // After each neighbour-list rebuild (grains were reordered; nobody moved more than the skin
  // since): a chance to prune per-grain work.
  virtual void after_rebuild(World&) {}
  // After the step's forces: removal and re-entry. The closing half kick may be put off until the
  // next step (simulation.cpp), so the velocities are not to be read here, and a grain whose
  // velocity is set here must have its force cleared, or the kick will still be added to it.
  virtual void end_step(World&) {}
  // Energy stored by this effect (gravitational, or elastic in wall contacts).
  virtual double potential_energy(const World&) const { return 0.0; }
};

struct ComposedEffect {
  std::string name;
  std::unique_ptr<Effect> effect;
};

// Builds, in acting order, exactly the effects (and walls) the scene names.
std::vector<ComposedEffect> compose_effects(const Scene& scene, World& world);
// Whether some composed effect needs per-grain contact counts from the pair loop.
bool needs_contact_counts(const Scene& scene);

}  // namespace grainstorm
