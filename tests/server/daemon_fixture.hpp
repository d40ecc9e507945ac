// A test fixture owning one grainstormd: started on demand, stopped with SIGTERM at the end (which
// must exit 0: a sanitizer report makes it fail), its log printed when the test failed.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "daemon.hpp"
#include "rpc_socket.hpp"
#include "store_probe.hpp"

namespace grainstorm::server_test {

class DaemonTest : public ::testing::Test {
 protected:
  void start(std::vector<std::string> args = {}) {
    daemon = std::make_unique<Daemon>(tmp.path() / "data", std::move(args));
  }
  std::unique_ptr<RpcSocket> connect(int receive_buffer_bytes = 0) const {
    return std::make_unique<RpcSocket>(daemon->port(), receive_buffer_bytes);
  }
  std::filesystem::path store_file() const { return tmp.path() / "data" / "grainstorm.db"; }
  // SQLite's integrity_check, or on PostgreSQL the store's own consistency: "ok" when sound.
  std::string store_check() const {
    return postgres_host() ? postgres_check(store_uri(tmp.path() / "data"))
                           : integrity_check(store_file());
  }
  void TearDown() override {
    if (daemon && daemon->pid() > 0) {
      EXPECT_EQ(daemon->terminate(), 0);
    }
    if (HasFailure() && daemon) std::cerr << "--- grainstormd log ---\n" << daemon->log();
  }

  TempDir tmp;
  std::unique_ptr<Daemon> daemon;
};

}  // namespace grainstorm::server_test
