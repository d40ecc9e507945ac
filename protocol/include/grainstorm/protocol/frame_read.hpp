// The inverse of frame_json.hpp: frames and summaries back from JSON, for clients that receive
// them over the wire (grainstorm watch) and print them like a local run. Throws
// nlohmann::json::exception on a document that to_json did not write.
#pragma once

#include <nlohmann/json.hpp>

#include "grainstorm/frame.hpp"

namespace grainstorm::protocol {

Frame frame_from_json(const nlohmann::json& doc);
// Everything but the scene (which stays JSON, under "scene").
Summary summary_from_json(const nlohmann::json& doc);

}  // namespace grainstorm::protocol
