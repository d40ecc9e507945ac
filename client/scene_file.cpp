#include "scene_file.hpp"

#include <iostream>

#include "commands.hpp"
#include "file_io.hpp"
#include "grainstorm/protocol/scene_json.hpp"

namespace grainstorm::client {

Scene load_scene(const std::string& file) {
  const std::string text = read_file(file);
  try {
    return protocol::parse_scene_text(text);
  } catch (const protocol::ValidationError& e) {
    std::cerr << "error: " << e.what() << '\n';
    exit_with(kExitUsage);
  }
}

}  // namespace grainstorm::client
