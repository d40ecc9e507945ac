// The subcommands that talk to grainstormd: submit, watch, info, status, list, cancel, result.
#pragma once

#include <CLI/CLI.hpp>

namespace grainstorm::client {

void add_remote_commands(CLI::App& app);

}  // namespace grainstorm::client
