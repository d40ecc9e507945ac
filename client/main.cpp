// grainstorm: the command-line client. Subcommands live in their own files (see commands.hpp).
#include <algorithm>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "remote_commands.hpp"
#include "suggest.hpp"

namespace {

// A first word that names no command is refused with the nearest command, before CLI11 would
// take it for an unexpected argument.
bool unknown_command(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    names.push_back(sub->get_name());
  }
  const std::string word = argv[1];
  if (std::find(names.begin(), names.end(), word) != names.end()) return false;
  std::cerr << "error: no command '" << word << "'";
  if (const auto near = grainstorm::client::nearest_name(word, names)) {
    std::cerr << "; did you mean '" << *near << "'?";
  }
  std::cerr << " (grainstorm --help lists the commands)\n";
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  namespace client = grainstorm::client;
  CLI::App app{"grainstorm: DEM simulation of charged granular beds"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "grainstorm " GRAINSTORM_VERSION);
  client::add_run_command(app);
  client::add_resume_commands(app);
  client::add_validate_command(app);
  client::add_accuracy_command(app);
  client::add_sweep_command(app);
  client::add_remote_commands(app);
  if (unknown_command(app, argc, argv)) return client::kExitUsage;
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    // CLI11 has an exit status per kind of usage error; the contract has one.
    return app.exit(e) == 0 ? 0 : client::kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return client::kExitFailure;
  }
  return 0;
}
