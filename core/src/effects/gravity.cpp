#include "effect.hpp"

namespace grainstorm {

namespace {
class GravityEffect final : public Effect {
 public:
  explicit GravityEffect(const Gravity& p) : g_(p.g) {}

  void add_forces(World& w) override {
    GrainState& s = w.grains;
    w.team.parallel_chunks(s.active, [&](int, std::int64_t begin, std::int64_t end) {
      for (std::int64_t i = begin; i < end; ++i) s.fz[i] -= s.mass[i] * g_;
    });
  }

  double potential_energy(const World& w) const override {
    const GrainState& s = w.grains;
    double e = 0.0;
    for (std::int64_t i = 0; i < s.active; ++i) e += s.mass[i] * g_ * s.z[i];
    return e;
  }

 private:
  double g_;
};
}  // namespace

std::unique_ptr<Effect> make_gravity(const Scene& scene, World&) {
  return std::make_unique<GravityEffect>(*scene.effects.gravity);
}

}  // namespace grainstorm
