#include <vector>

#include "charge_rule.hpp"
#include "effect.hpp"

namespace grainstorm {

namespace {
// The paper's kinematic floor: no spring; a grain whose bottom reaches z = 0 is put on the floor,
// launched straight up at v0, and (with charging) neutralized and repolarized.
class SplashFloorEffect final : public Effect {
 public:
  explicit SplashFloorEffect(const SplashFloor& p) : v0_(p.v0) {}

  // On the team, each chunk counting its own splashes; the counts are integers, so their sum does
  // not depend on the split.
  void after_drift(World& w) override {
    GrainState& s = w.grains;
    const bool growing = !s.grow_to.empty();  // a growing grain meets the floor at full size
    tallies_.assign(static_cast<std::size_t>(w.team.chunks()), {});
    w.team.parallel_chunks(s.active, [&](int part, std::int64_t begin, std::int64_t end) {
      Tally t;  // stored once: the chunks' tallies share cache lines across the threads
      for (std::int64_t i = begin; i < end; ++i) {
        const double r = growing ? s.full_radius(i) : s.radius[i];
        if (s.z[i] - r > 0.0) continue;
        s.z[i] = r;
        s.vx[i] = 0.0;
        s.vy[i] = 0.0;
        s.vz[i] = v0_;
        ++t.hits;
        if (s.charged()) {
          t.charge -= s.net_charge(i);
          polarize_fresh(s, i);
        }
      }
      tallies_[part] = t;
    });
    for (const Tally& t : tallies_) {
      w.counters.floor_hits += t.hits;
      w.ledger.floor += t.charge;
    }
  }

 private:
  struct Tally {
    std::int64_t hits = 0;
    std::int64_t charge = 0;  // the floor's change to the grains' charge
  };
  double v0_;
  std::vector<Tally> tallies_;
};
}  // namespace

std::unique_ptr<Effect> make_splash_floor(const Scene& scene, World&) {
  return std::make_unique<SplashFloorEffect>(*scene.effects.splash_floor);
}

}  // namespace grainstorm
