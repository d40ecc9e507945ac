// Checkpoints: a Simulation's complete state at a step boundary, from which it goes on bit for bit
// as if it had never stopped (Simulation::checkpoint() and Simulation(scene, checkpoint)).
//
// Format (version 1): a 56-byte header, then the body.
//   bytes  0-7   magic "\x89GSCKPT\n"
//   bytes  8-11  format version (uint32)
//   bytes 12-15  0x01020304 as written (uint32): the byte order of the machine that wrote it
//   bytes 16-23  scene fingerprint (uint64, scene_fingerprint)
//   bytes 24-31  step (int64)
//   bytes 32-39  frames produced so far (int64): the next frame's seq
//   bytes 40-47  body length in bytes (uint64)
//   bytes 48-55  checksum of the body (uint64, a 64-bit multiply-xorshift hash of its words)
// All integers and doubles are in the writer's byte order; the body is the state of each part of
// the simulation in turn (grains, neighbour list, effects, run averages), written as raw values,
// so a checkpoint moves between machines of one architecture, not across byte orders. The
// checksum catches a torn or damaged file; a checkpoint is trusted like any other input file
// once it passes it.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "grainstorm/scene.hpp"

namespace grainstorm {

inline constexpr std::uint32_t kCheckpointVersion = 1;
inline constexpr std::size_t kCheckpointHeaderBytes = 56;

// A checkpoint that cannot be used: not one, of another format version or byte order, torn,
// damaged, or of another scene. what() says which.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CheckpointInfo {
  std::uint32_t version = 0;
  std::uint64_t scene_fingerprint = 0;
  std::int64_t step = 0;
  std::int64_t frames = 0;  // frames produced up to the checkpoint: the next frame's seq
};

// Reads and checks the header and the body's checksum; throws CheckpointError.
CheckpointInfo inspect_checkpoint(std::string_view checkpoint);

// A hash of every field of the scene except run.steps: a checkpoint resumes only under the scene
// that wrote it, with run.steps free so that a finished run can be extended.
std::uint64_t scene_fingerprint(const Scene& scene);

}  // namespace grainstorm
