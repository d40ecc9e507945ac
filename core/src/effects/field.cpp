#include "effect.hpp"

namespace grainstorm {

namespace {
// F_z = -Q / Q*: the field points down, so negative grains are pushed up; at Q = -Q* the force on
// a unit mass equals its weight.
class FieldEffect final : public Effect {
 public:
  explicit FieldEffect(const Field& p)
      : per_unit_(-1.0 / (static_cast<double>(kChargeScale) * p.levitation_charge)) {}

  void add_forces(World& w) override {
    GrainState& s = w.grains;
    w.team.parallel_chunks(s.active, [&](int, std::int64_t begin, std::int64_t end) {
      for (std::int64_t i = begin; i < end; ++i) {
        s.fz[i] += per_unit_ * static_cast<double>(s.net_charge(i));
      }
    });
  }

 private:
  double per_unit_;
};
}  // namespace

std::unique_ptr<Effect> make_field(const Scene& scene, World&) {
  return std::make_unique<FieldEffect>(*scene.effects.field);
}

}  // namespace grainstorm
