#include "scene_file.hpp"

#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "commands.hpp"
#include "grainstorm/protocol/scene_json.hpp"

namespace grainstorm::client {

namespace {

std::string read_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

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
