// Whole-file reads and crash-safe writes for the run directories.
#pragma once

#include <filesystem>
#include <string>

namespace grainstorm::client {

// Throws std::runtime_error: "cannot <what> <file>: <errno text>".
[[noreturn]] void fail_on(const std::string& what, const std::filesystem::path& file);
// All of `bytes` to `fd` (retrying short writes).
void write_all(int fd, const std::string& bytes, const std::filesystem::path& file);
// The whole of a file.
std::string read_file(const std::filesystem::path& file);
// Writes `bytes` to a temporary file beside `file`, syncs it, renames it over `file` and syncs the
// directory: a crash leaves the old file or the new one.
void write_file_atomically(const std::filesystem::path& file, const std::string& bytes);

}  // namespace grainstorm::client
