// A client that watches a long job on its own connection and thread while a test attacks the
// daemon: the stream every attack must leave going.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "rpc_socket.hpp"

namespace grainstorm::server_test {

class Bystander {
 public:
  // Submits a long job (with `token` when the daemon needs one) and watches it from frame 0.
  explicit Bystander(unsigned short port, std::string token = "");
  ~Bystander();
  Bystander(const Bystander&) = delete;
  Bystander& operator=(const Bystander&) = delete;

  const std::string& job() const { return job_; }
  // Waits for a frame later than any it had when called: the stream goes on.
  void expect_streaming();
  // Cancels the job and waits for the end of its stream: cancelled, every frame once and in order
  // or inside a job.gap (a reader under load may fall behind).
  void finish();

 private:
  void read_stream();

  unsigned short port_;
  std::string token_;
  std::string job_;
  RpcSocket socket_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::int64_t covered_ = 0;  // frames 0 .. covered_ - 1 arrived or were announced as a gap
  bool out_of_order_ = false;
  std::string end_;  // the terminal state, once it came
  std::thread reader_;
};

}  // namespace grainstorm::server_test
