// The subcommands that talk to grainstormd: submit, watch, info, status, list, cancel, result.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "grainstorm/protocol/rpc.hpp"

namespace grainstorm::client {

void add_remote_commands(CLI::App& app);
// `params` with "token": --token-file's, else $GRAINSTORM_TOKEN's; unchanged when neither is set.
nlohmann::json with_token(nlohmann::json params, const std::string& token_file);
// A server's error on stderr as "error: <message>: <path>: <reason>"; exits with the usage status
// for invalid params (as for a local invalid scene), else 1.
[[noreturn]] void report_server_error(const protocol::rpc::Error& e);
// `grainstorm extend ID --steps M --server ADDR`: job.extend, the job printed as `status` does.
void extend_job(const std::string& server, const std::string& token_file, const std::string& id,
                std::int64_t steps, bool as_json);

}  // namespace grainstorm::client
