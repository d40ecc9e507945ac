#include "cli_process.hpp"

#include <fcntl.h>
#include <pty.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "gtest/gtest.h"

extern char** environ;

namespace grainstorm::cli_test {

Scratch::Scratch() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string("grainstorm-cli-") + info->test_suite_name() + "-" +
                           info->name() + "-" + std::to_string(getpid());
  dir_ = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_);
}

Scratch::~Scratch() {
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

std::filesystem::path Scratch::write(const std::string& name, const std::string& text) const {
  const std::filesystem::path file = dir_ / name;
  std::ofstream(file) << text;
  return file;
}

std::string Scratch::read(const std::string& name) const {
  std::ifstream in(dir_ / name);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

namespace {

// The binary with `args`, stdout to the scratch's "stdout" file and stderr to its "stderr" file,
// or, with a terminal, to that terminal's `side` (its other end, `terminal`, closed in the child).
pid_t spawn(const Scratch& scratch, const std::vector<std::string>& args, int side = -1,
            int terminal = -1) {
  std::vector<std::string> argv_text{GRAINSTORM_CLI};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out = (scratch.dir() / "stdout").string();
  const std::string err = (scratch.dir() / "stderr").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (side < 0) {
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  } else {
    posix_spawn_file_actions_adddup2(&actions, side, 2);
    posix_spawn_file_actions_addclose(&actions, terminal);
  }
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv_text[0]);
  return pid;
}

}  // namespace

pid_t start(const Scratch& scratch, const std::vector<std::string>& args) {
  return spawn(scratch, args);
}

int wait_exit_code(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

Outcome run(const Scratch& scratch, const std::vector<std::string>& args) {
  Outcome o;
  o.exit_code = wait_exit_code(start(scratch, args));
  o.out = scratch.read("stdout");
  o.err = scratch.read("stderr");
  return o;
}

Outcome run_in_terminal(const Scratch& scratch, const std::vector<std::string>& args) {
  int terminal = -1, side = -1;
  if (::openpty(&terminal, &side, nullptr, nullptr, nullptr) != 0) {
    throw std::runtime_error("openpty failed");
  }
  const pid_t pid = spawn(scratch, args, side, terminal);
  ::close(side);
  Outcome o;
  // The terminal reads EIO once the child, its last writer, is gone.
  char chunk[4096];
  for (ssize_t n; (n = ::read(terminal, chunk, sizeof chunk)) > 0;) o.err.append(chunk, n);
  ::close(terminal);
  o.exit_code = wait_exit_code(pid);
  o.out = scratch.read("stdout");
  return o;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace grainstorm::cli_test
