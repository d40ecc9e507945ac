// The shipped scenes (scenes/*.json), loaded through the protocol layer as users load them.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include "grainstorm/protocol/scene_json.hpp"

namespace grainstorm::test {

inline Scene load_scene(const std::string& name) {
  std::ifstream in(std::string(GRAINSTORM_SCENES_DIR) + "/" + name);
  std::stringstream text;
  text << in.rdbuf();
  return protocol::parse_scene_text(text.str());
}

}  // namespace grainstorm::test
