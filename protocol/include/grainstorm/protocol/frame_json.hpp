// Frames and summaries as JSON (the keys of ../shared/spec/interfaces.md); keys of effects that
// are not simulated are omitted.
#pragma once

#include <nlohmann/json.hpp>

#include "grainstorm/frame.hpp"
#include "grainstorm/scene.hpp"

namespace grainstorm::protocol {

nlohmann::json to_json(const Frame& frame);
// Includes the completed scene under "scene".
nlohmann::json to_json(const Summary& summary, const Scene& scene);

// An upper bound on the bytes of to_json(frame).dump() for any frame of `scene`, and on the number
// of frames a run of it writes: what the daemon checks a scene against before it stores a frame.
std::int64_t frame_bytes_bound(const Scene& scene);
std::int64_t frame_count_bound(const Scene& scene);

}  // namespace grainstorm::protocol
