// Runs the grainstorm binary in a scratch directory and captures what it printed.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace grainstorm::cli_test {

struct Outcome {
  int exit_code = -1;  // -1: killed by a signal
  std::string out;
  std::string err;
};

// A fresh directory per test, removed afterwards.
class Scratch {
 public:
  Scratch();
  ~Scratch();
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const;
  std::string read(const std::string& name) const;

 private:
  std::filesystem::path dir_;
};

// Starts `grainstorm args...` with stdout and stderr going to files in the scratch directory.
pid_t start(const Scratch& scratch, const std::vector<std::string>& args);
int wait_exit_code(pid_t pid);
Outcome run(const Scratch& scratch, const std::vector<std::string>& args);
// As run(), with stderr on a pseudo-terminal (what a user at a terminal sees there, escapes
// included) and stdout to a file.
Outcome run_in_terminal(const Scratch& scratch, const std::vector<std::string>& args);

std::vector<std::string> lines(const std::string& text);

}  // namespace grainstorm::cli_test
