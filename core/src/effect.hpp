// An effect is one physical ingredient of a scene (gravity, a floor, the field, ...). The scene
// composes only those it names (effect_registry.hpp); each acts through per-step hooks, one
// virtual call per effect per step, never per grain or pair.
#pragma once

#include <memory>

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
  // Energy stored by this effect; its row in the effect table says which kind (EffectStyle).
  virtual double potential_energy(const World&) const { return 0.0; }
  // What the effect carries from step to step besides World (a checkpoint holds it); most
  // effects carry nothing.
  virtual void save(StateWriter&) const {}
  virtual void load(StateReader&) {}
};

}  // namespace grainstorm
