// Small scenes built in C++ for core tests (no JSON involved).
#pragma once

#include <array>
#include <cmath>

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
