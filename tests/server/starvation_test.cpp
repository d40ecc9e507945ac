// No client can starve the others or make the daemon hold much for it: pipelined heavy reads,
// slow senders, idle and non-reading connections, writes waiting for the store, big frames to
// watchers that never read. These check progress, order and memory, never elapsed time; the
// latencies are measured by bench/hostile_load.sh (docs/server.md, Limits).
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>

#include "bystander.hpp"
#include "daemon_fixture.hpp"
#include "store_probe.hpp"
#include "test_scene.hpp"

namespace grainstorm::server_test {
namespace {

using nlohmann::json;

int error_code(const json& response) {
  return response.at("error").at("code").get<int>();
}

std::string reason(const json& response) {
  return response.at("error").at("data").value("reason", "");
}

json request(int id, const std::string& method, json params) {
  return {{"jsonrpc", "2.0"}, {"id", id}, {"method", method}, {"params", std::move(params)}};
}

// `count` queued jobs, submitted 100 to a batch (a long job must hold the workers).
void queue_jobs(RpcSocket& client, int count) {
  for (int done = 0; done < count; done += 100) {
    json batch = json::array();
    for (int i = done; i < std::min(count, done + 100); ++i) {
      batch.push_back(request(i, "job.submit", {{"scene", tiny_scene(1000 + i, 300, 100)}}));
    }
    client.send_line(batch);
    ASSERT_TRUE(client.next());
  }
}

// A connection the daemon accepts and serves, once one of its slots is free again (a refused
// one gets its refusal as its first line).
TEST_F(DaemonTest, TwoClientsPipeliningHeavyReadsStarveNoOneAndAreHeldToTheirBudgets) {
  constexpr std::size_t kBuffer = 256 * 1024;
  start({"--workers", "1", "--stream-buffer-bytes", std::to_string(kBuffer)});
  Bystander bystander(daemon->port());
  auto client = connect();
  queue_jobs(*client, 300);
  const std::size_t answer_bytes = client->result("job.list").dump().size();  // ~90 KB
  const long baseline = daemon->rss_kib();
  // Two clients that send 100 such reads each and read nothing back meanwhile.
  auto greedy = std::array{connect(4096), connect(4096)};
  for (auto& g : greedy) {
    std::string pipeline;
    for (int i = 0; i < 100; ++i) pipeline += request(i, "job.list", json::object()).dump() + "\n";
    g->send_raw(pipeline);
  }
  // A third client is served all along, and a stream goes on.
  auto third = connect();
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(third->result("server.info").contains("queued"));
  bystander.expect_streaming();
  // What the greedy clients made the daemon hold is bounded by their stream buffers (and one
  // answer each), not their 2 x 9 MB of answers; the bystander's frames are small.
  EXPECT_LT(third->result("server.info").at("queued_bytes").get<std::size_t>(),
            2 * (kBuffer + answer_bytes + 1024) + 65536);
  const long held = daemon->rss_kib();
  std::cerr << "RSS before the pipelines " << baseline << " KiB, during " << held << " KiB\n";
#if !defined(__SANITIZE_THREAD__)  // TSan's shadow memory is never returned: it measures TSan
  EXPECT_LT(held - baseline, 32 * 1024);
#endif
  // ... and they get every answer, in order, once they read.
  for (auto& g : greedy) {
    for (int i = 0; i < 100; ++i) {
      const auto answer = g->next();
      ASSERT_TRUE(answer);
      ASSERT_EQ(answer->at("id"), i);
      EXPECT_EQ(answer->at("result").at("jobs").size(), 301u);
    }
  }
  bystander.finish();
}

TEST_F(DaemonTest, SlowSendersAreCutOffAtTheRequestTimeoutAndTheirSlotsFreed) {
  start({"--workers", "1", "--max-connections", "4", "--request-timeout", "2"});
  std::vector<std::unique_ptr<RpcSocket>> slow;
  for (int i = 0; i < 3; ++i) {
    slow.push_back(connect());
    slow.back()->send_raw("{\"jsonrpc\"");  // a request that never ends
  }
  auto client = connect();  // the fourth and last slot: served
  EXPECT_TRUE(client->result("server.info").contains("limits"));
  auto refused = connect();
  EXPECT_EQ(error_code(refused->next().value_or(json::object())), -32004);
  // One trickles a byte at a time: the timeout runs from a line's first byte, not its last.
  std::atomic<bool> cut{false};
  std::thread trickle([&] {
    while (!cut) {
      try {
        slow[0]->send_raw(" ");
      } catch (const std::exception&) {
        return;  // the daemon has closed it
      }
      std::this_thread::sleep_for(100ms);  // the attacker's pace, not a synchronization
    }
  });
  for (auto& s : slow) {
    const auto farewell = s->next();
    ASSERT_TRUE(farewell);
    EXPECT_EQ(error_code(*farewell), -32004);
    EXPECT_NE(reason(*farewell).find("must arrive whole within 2 s"), std::string::npos);
    EXPECT_TRUE(s->closed_by_peer());
  }
  cut = true;
  trickle.join();
  // Each slot frees before its socket closes, so the three seen closed are free now.
  std::vector<std::unique_ptr<RpcSocket>> fresh;
  for (int i = 0; i < 3; ++i) {
    fresh.push_back(connect());
    EXPECT_TRUE(fresh.back()->result("server.info").contains("limits"));
  }
  EXPECT_TRUE(client->result("server.info").contains("limits"));
}

TEST_F(DaemonTest, IdleConnectionsAreClosedAtTheIdleTimeoutButWatchersAreNot) {
  start({"--workers", "1", "--idle-timeout", "1"});
  Bystander bystander(daemon->port());  // sends nothing once it watches
  auto idle = connect();
  const auto farewell = idle->next();
  ASSERT_TRUE(farewell);
  EXPECT_EQ(error_code(*farewell), -32004);
  EXPECT_NE(reason(*farewell).find("no request for 1 s"), std::string::npos);
  EXPECT_TRUE(idle->closed_by_peer());
  // The watcher has been silent for longer than that, and is still served.
  bystander.expect_streaming();
  bystander.finish();
}

TEST_F(DaemonTest, AClientThatStopsReadingIsClosedAtTheWriteTimeout) {
  start({"--workers", "1", "--write-timeout", "1", "--stream-buffer-bytes", "65536"});
  auto client = connect();  // only small answers to it, which a loaded machine cannot hold up
  // 12 MB of frames in the store: more than the kernel's socket buffers take (4 MB at most).
  const std::string id =
      client->result("job.submit", {{"scene", tiny_scene(3, 300, 1, 2000)}}).at("id");
  wait_for_state(*client, id, "succeeded");
  auto stalled = connect(4096);
  stalled->send_line(request(1, "job.watch", {{"id", id}}));
  // Watching, then closed by the daemon: only the client's own connection is left.
  const auto count_becomes = [&](int watchers, int connections) {
    const auto deadline = std::chrono::steady_clock::now() + 120s;
    for (json info;; std::this_thread::sleep_for(10ms)) {  // polls, not a synchronization
      info = client->result("server.info");
      if (info.at("watchers") == watchers && info.at("connections") == connections) return true;
      if (std::chrono::steady_clock::now() > deadline) return false;
    }
  };
  EXPECT_TRUE(count_becomes(1, 2));
  EXPECT_TRUE(count_becomes(0, 1));
}

// Another process holding the store's write lock: the write waits for it, nothing else does.
TEST_F(DaemonTest, ReadsAreAnsweredWhileAWriteWaitsForTheStore) {
  if (postgres_host()) GTEST_SKIP() << "SQLite's file lock";
  start({"--workers", "1"});
  auto client = connect();
  const std::string done =
      client->result("job.submit", {{"scene", tiny_scene(1, 300, 100)}}).at("id");
  wait_for_state(*client, done, "succeeded");
  std::atomic<int> order{0};
  int reads_done = 0, write_done = 0;
  {
    const StoreLock lock(store_file());
    // Two writers, as many as there are request threads: they wait apart from the reads.
    auto writer = connect();
    auto other_writer = connect();
    writer->send_line(request(1, "job.submit", {{"scene", tiny_scene(2, 300, 100)}}));
    other_writer->send_line(request(1, "job.cancel", {{"id", "no-such-job"}}));
    std::thread answer([&] {
      const auto refused = writer->next();
      write_done = ++order;
      ASSERT_TRUE(refused);
      EXPECT_EQ(error_code(*refused), -32008);  // after SQLite's busy timeout: an error, no hang
    });
    auto reader = connect();
    EXPECT_EQ(reader->result("job.status", {{"id", done}}).at("state"), "succeeded");
    EXPECT_EQ(reader->result("job.list").at("jobs").size(), 1u);
    EXPECT_TRUE(reader->result("job.result", {{"id", done}}).contains("summary"));
    EXPECT_TRUE(reader->result("server.info").contains("store"));
    reads_done = ++order;
    answer.join();
  }
  EXPECT_LT(reads_done, write_done) << "the reads waited for the write";
  EXPECT_TRUE(client->result("job.submit", {{"scene", tiny_scene(2, 300, 100)}}).contains("id"));
}

TEST_F(DaemonTest, WatchersOfBigFramesThatNeverReadHoldOneFrameEachWhateverTheBuffer) {
  start({"--workers", "1", "--stream-buffer-bytes", "1048576", "--max-frame-bytes", "4194304",
         "--write-timeout", "600"});
  auto client = connect();
  // 6 frames of ~1.3 MB (60000 histogram bins), larger than the stream buffer.
  const std::string id =
      client->result("job.submit", {{"scene", tiny_scene(4, 6, 1, 60000)}}).at("id");
  wait_for_state(*client, id, "succeeded");  // a replay has every frame; a live stream may not
  const Stream whole = watch_to_end(*client, id);
  ASSERT_EQ(whole.frames.size(), 6u);
  std::size_t smallest = SIZE_MAX, largest = 0;
  for (const json& frame : whole.frames) {
    smallest = std::min(smallest, frame.dump().size());
    largest = std::max(largest, frame.dump().size());
  }
  ASSERT_GT(smallest, 1100000u);
  const long baseline = daemon->rss_kib();
  std::vector<std::unique_ptr<RpcSocket>> stalled;
  for (int i = 0; i < 10; ++i) {
    stalled.push_back(connect(4096));
    stalled.back()->send_line(request(1, "job.watch", {{"id", id}}));
  }
  // Each replay stops with one frame queued: it fits only in an empty outbox.
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  json info;
  do {
    std::this_thread::sleep_for(10ms);  // polls for the replays to stall, not a synchronization
    info = client->result("server.info");
  } while (info.at("queued_bytes").get<std::size_t>() < 10 * smallest &&
           std::chrono::steady_clock::now() < deadline);
  const auto queued = info.at("queued_bytes").get<std::size_t>();
  EXPECT_GE(queued, 10 * smallest);
  EXPECT_LT(queued, 10 * (largest + 200));  // one frame line each
  const long held = daemon->rss_kib();
  std::cerr << "RSS before the watchers " << baseline << " KiB, with them " << held << " KiB\n";
#if !defined(__SANITIZE_THREAD__)
  EXPECT_LT(held - baseline, 48 * 1024);  // was 64 frames (~90 MB) per watcher
#endif
  // Reading at last, each gets its frames in order (the first in full).
  for (auto& s : stalled) {
    ASSERT_TRUE(s->next());  // the watch's answer
    for (std::int64_t seq = 0; seq < (&s == &stalled.front() ? 6 : 1); ++seq) {
      const auto frame = s->next_notification();
      ASSERT_TRUE(frame);
      ASSERT_EQ(frame->at("params").at("frame").at("seq"), seq);
    }
  }
}

}  // namespace
}  // namespace grainstorm::server_test
