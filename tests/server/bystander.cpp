#include "bystander.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "test_scene.hpp"

namespace grainstorm::server_test {

using nlohmann::json;

namespace {

json with_token(json params, const std::string& token) {
  if (!token.empty()) params["token"] = token;
  return params;
}

}  // namespace

Bystander::Bystander(unsigned short port, std::string token)
    : port_(port), token_(std::move(token)), socket_(port) {
  job_ =
      socket_.result("job.submit", with_token({{"scene", long_scene(77)}}, token_)).value("id", "");
  wait_for_state(socket_, job_, "running");
  socket_.result("job.watch", {{"id", job_}});
  reader_ = std::thread([this] { read_stream(); });
}

Bystander::~Bystander() {
  if (reader_.joinable()) finish();
}

void Bystander::read_stream() {
  for (;;) {
    const auto message = socket_.next_notification(120s);
    std::lock_guard lock(mutex_);
    if (!message) {
      end_ = "(no message for 120 s)";
      break;
    }
    const json& params = message->at("params");
    const std::string method = message->at("method");
    if (method == "job.frame") {
      const std::int64_t seq = params.at("frame").at("seq");
      out_of_order_ = out_of_order_ || seq != covered_;
      covered_ = seq + 1;
    } else if (method == "job.gap") {
      out_of_order_ = out_of_order_ || params.at("from_seq") != covered_;
      covered_ = params.at("to_seq").get<std::int64_t>() + 1;
    } else if (method == "job.state") {
      const std::string state = params.at("state");
      if (state != "queued" && state != "running") {
        end_ = state;
        break;
      }
    }
    changed_.notify_all();
  }
  changed_.notify_all();
}

void Bystander::expect_streaming() {
  std::unique_lock lock(mutex_);
  const std::int64_t before = covered_;
  const bool more =
      changed_.wait_for(lock, 120s, [&] { return covered_ > before || !end_.empty(); });
  EXPECT_TRUE(more && end_.empty()) << "the bystander's stream stopped at frame " << covered_
                                    << (end_.empty() ? "" : ", ended " + end_);
}

void Bystander::finish() {
  RpcSocket(port_).result("job.cancel", with_token({{"id", job_}}, token_));
  reader_.join();
  EXPECT_EQ(end_, "cancelled");
  EXPECT_FALSE(out_of_order_) << "frames out of order, twice, or missing without a job.gap";
  EXPECT_GT(covered_, 0);
}

}  // namespace grainstorm::server_test
