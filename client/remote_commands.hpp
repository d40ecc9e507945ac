// The subcommands that talk to grainstormd: submit, watch, info, status, list, cancel, result.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

namespace grainstorm::client {

void add_remote_commands(CLI::App& app);
// `grainstorm extend ID --steps M --server ADDR`: job.extend, the job printed as `status` does.
void extend_job(const std::string& server, const std::string& token_file, const std::string& id,
                std::int64_t steps, bool as_json);

}  // namespace grainstorm::client
