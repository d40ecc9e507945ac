// Subcommands of `grainstorm`. Each add_* registers one subcommand on the app; its callback does
// the work and reports a non-zero exit status by throwing CLI::RuntimeError(code), CLI11's idiom,
// so main.cpp stays a list of registrations. Exit statuses are documented in docs/cli.md.
#pragma once

#include <CLI/CLI.hpp>

namespace grainstorm::client {

inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;          // bad command line or invalid scene
inline constexpr int kExitInterrupted = 130;  // SIGINT, as a shell reports a signal-killed job

[[noreturn]] inline void exit_with(int code) {
  throw CLI::RuntimeError(code);
}

void add_run_command(CLI::App& app);
void add_resume_commands(CLI::App& app);  // resume and extend
void add_validate_command(CLI::App& app);
void add_accuracy_command(CLI::App& app);
void add_sweep_command(CLI::App& app);

}  // namespace grainstorm::client
