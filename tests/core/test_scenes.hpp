// Small scenes built in C++ for core tests (no JSON involved).
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "grainstorm/scene.hpp"
#include "grainstorm/simulation.hpp"

namespace grainstorm::test {

// No effects at all: a plain floor wall at z = 0, a wide periodic box, monodisperse grains.
inline Scene bare_scene() {
  Scene s;
  s.box.x = 20.0;
  s.box.y = 20.0;
  s.grains.polydispersity = 0.0;
  s.run.steps = 1000;
  s.run.warmup_steps = 0;
  s.output.every = 100;
  return s;
}

inline InitialGrain grain(std::array<double, 3> pos, std::array<double, 3> vel = {},
                          double diameter = 1.0) {
  InitialGrain g;
  g.pos = pos;
  g.vel = vel;
  g.diameter = diameter;
  return g;
}

// 64 grains on an 8 x 8 grid of pitch 2.5 d across bare_scene's 20 d box, grain k at height
// z(k): while they move only up and down, none touches another.
template <class Height>
std::vector<InitialGrain> spaced_grid(Height z) {
  std::vector<InitialGrain> grains;
  for (int k = 0; k < 64; ++k) {
    grains.push_back(grain({1.25 + 2.5 * (k % 8), 1.25 + 2.5 * (k / 8), z(k)}));
  }
  return grains;
}

inline double distance(const Snapshot& s, std::size_t a, std::size_t b) {
  double sum = 0.0;
  for (int k = 0; k < 3; ++k) sum += (s.pos[a][k] - s.pos[b][k]) * (s.pos[a][k] - s.pos[b][k]);
  return std::sqrt(sum);
}

// Observer that keeps every frame.
struct Recorder : Observer {
  std::vector<Frame> frames;
  void on_frame(const Frame& f) override { frames.push_back(f); }
};

}  // namespace grainstorm::test
