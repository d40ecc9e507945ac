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

}  // namespace grainstorm::protocol
