// grainstorm: the command-line client. Subcommands live in their own files (see commands.hpp).
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "remote_commands.hpp"

int main(int argc, char** argv) {
  namespace client = grainstorm::client;
  CLI::App app{"grainstorm: DEM simulation of charged granular beds"};
  app.require_subcommand(1);
  client::add_run_command(app);
  client::add_resume_commands(app);
  client::add_validate_command(app);
  client::add_accuracy_command(app);
  client::add_sweep_command(app);
  client::add_remote_commands(app);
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
