// Fuzzes the scene reader and what a scene that validates makes a run allocate: text in,
// parse_scene_text, and for a scene it accepts, the completed scene read back, a Simulation built
// and stepped, and a frame measured and written. Rejections (ValidationError) and stopped runs
// (SimulationFailure) are answers; anything else escaping, or a sanitizer report, is a bug.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "grainstorm/protocol/frame_json.hpp"
#include "grainstorm/protocol/scene_json.hpp"
#include "grainstorm/simulation.hpp"

namespace {

namespace gs = grainstorm;

// Runs stay small so that each input takes milliseconds; the budget check() enforces is what
// bounds the rest (box, grid, profile, histogram).
constexpr std::int64_t kMaxGrains = 400;
constexpr std::int64_t kSteps = 5;

void run_briefly(gs::Scene scene) {
  if (scene.grains.count > kMaxGrains) return;
  scene.run.threads = 1;
  try {
    gs::Simulation simulation(scene);
    simulation.advance(std::min(kSteps, scene.run.steps));
    const std::string frame = gs::protocol::to_json(simulation.frame()).dump();
    if (static_cast<std::int64_t>(frame.size()) > gs::protocol::frame_bytes_bound(scene)) {
      throw std::logic_error("a frame is larger than frame_bytes_bound");
    }
  } catch (const gs::SimulationFailure&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  gs::Scene scene;
  try {
    scene = gs::protocol::parse_scene_text(text);
  } catch (const gs::protocol::ValidationError&) {
    return 0;
  }
  // The completed scene is itself a valid scene that reads back to the same completed scene.
  const nlohmann::json completed = gs::protocol::to_json(scene);
  if (gs::protocol::to_json(gs::protocol::parse_scene(completed)) != completed) {
    throw std::logic_error("the completed scene does not read back to itself");
  }
  run_briefly(scene);
  return 0;
}
