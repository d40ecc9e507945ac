#include "charge_rule.hpp"
#include "effects/factories.hpp"

namespace grainstorm {

namespace {
// The paper's kinematic floor: no spring; a grain whose bottom reaches z = 0 is put on the floor,
// launched straight up at v0, and (with charging) neutralized and repolarized.
class SplashFloorEffect final : public Effect {
 public:
  explicit SplashFloorEffect(const SplashFloor& p) : v0_(p.v0) {}

  void after_drift(World& w) override {
    GrainState& s = w.grains;
    for (std::int64_t i = 0; i < s.active; ++i) {
      if (s.z[i] - s.radius[i] > 0.0) continue;
      s.z[i] = s.radius[i];
      s.vx[i] = 0.0;
      s.vy[i] = 0.0;
      s.vz[i] = v0_;
      ++w.counters.floor_hits;
      if (s.charged()) {
        w.ledger.floor -= s.net_charge(i);
        polarize_fresh(s, i);
      }
    }
  }

 private:
  double v0_;
};
}  // namespace

std::unique_ptr<Effect> make_splash_floor(const SplashFloor& params) {
  return std::make_unique<SplashFloorEffect>(params);
}

}  // namespace grainstorm
