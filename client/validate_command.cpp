// grainstorm validate SCENE.json [--json]: the completed scene with its derived values.
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "grainstorm/protocol/scene_json.hpp"
#include "scene_file.hpp"

namespace grainstorm::client {

namespace {

struct ValidateOptions {
  std::string scene_file;
  bool json = false;
};

void validate(const ValidateOptions& opts) {
  const nlohmann::json description = protocol::describe(load_scene(opts.scene_file));
  std::cout << (opts.json ? description.dump() : description.dump(2)) << '\n';
}

}  // namespace

void add_validate_command(CLI::App& app) {
  auto opts = std::make_shared<ValidateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "validate", "Check a scene and print it completed with defaults and derived values");
  cmd->add_option("scene", opts->scene_file, "Scene JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", opts->json, "Print on one line instead of indented");
  cmd->callback([opts] { validate(*opts); });
}

}  // namespace grainstorm::client
