// Small scenes that keep the server tests fast: 20 grains in a 4 x 4 box with charging.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

namespace grainstorm::server_test {

inline nlohmann::json tiny_scene(std::uint64_t seed = 1, std::int64_t steps = 2000,
                                 std::int64_t every = 100, int histogram_bins = 8) {
  return {{"version", 1},
          {"name", "tiny-" + std::to_string(seed)},
          {"seed", seed},
          {"box", {{"x", 4}, {"y", 4}, {"sides", "periodic"}}},
          {"grains", {{"count", 20}}},
          {"effects",
           {{"gravity", {{"g", 1}}},
            {"splash_floor", {{"v0", 2.7}}},
            {"field", {{"levitation_charge", 50}}},
            {"charging", {{"rule", "share"}}}}},
          {"run", {{"steps", steps}, {"warmup_steps", steps / 4}}},
          {"output", {{"every", every}, {"histogram_bins", histogram_bins}}}};
}

// Long enough to still be running when a test acts on it (about 1.5 us per step here), yet it
// stops at once when cancelled.
inline nlohmann::json long_scene(std::uint64_t seed = 1) {
  return tiny_scene(seed, 20000000, 1000);
}

// Walls, the vibrating floor, charging, the field and levitation removal, a frame every 200 steps.
inline nlohmann::json batch_scene(std::uint64_t seed, std::int64_t steps) {
  return {{"name", "batch-" + std::to_string(seed)},
          {"seed", seed},
          {"box", {{"x", 5}, {"y", 5}, {"sides", "walls"}}},
          {"grains", {{"count", 60}}},
          {"effects",
           {{"gravity", nlohmann::json::object()},
            {"vibrating_floor", nlohmann::json::object()},
            {"charging", nlohmann::json::object()},
            {"field", {{"levitation_charge", 3}}},
            {"levitation_removal", nlohmann::json::object()}}},
          {"run", {{"steps", steps}, {"warmup_steps", steps / 4}}},
          {"output", {{"every", 200}}}};
}

}  // namespace grainstorm::server_test
