// Backpressure: a watcher that never reads costs bounded memory and nobody else is slowed;
// one that disconnects leaves nothing behind.
#include <map>
#include <thread>

#include "daemon_fixture.hpp"
#include "test_scene.hpp"

namespace grainstorm::server_test {
namespace {

using nlohmann::json;

constexpr std::int64_t kHeavyFrames = 1000;

// Frames of about 40 KB (a 2000-bin histogram) every step: about 40 MB in all.
json heavy_scene(std::uint64_t seed) {
  return tiny_scene(seed, kHeavyFrames, 1, 2000);
}

// The first seq not in `frames`.
std::int64_t first_missing(const std::map<std::int64_t, json>& frames) {
  std::int64_t seq = 0;
  for (const auto& [s, frame] : frames) {
    if (s != seq) break;
    ++seq;
  }
  return seq;
}

// Reads a job's stream as a careful client does: after a job.gap it watches again from the first
// frame it lacks (an older gap may still be in flight, so not simply the gap's from_seq). Returns
// the frames by seq (each once) and counts the gaps.
std::map<std::int64_t, json> read_recovering(RpcSocket& socket, const std::string& id, int& gaps) {
  std::map<std::int64_t, json> frames;
  socket.result("job.watch", {{"id", id}});
  bool ended = false;
  while (!ended || static_cast<std::int64_t>(frames.size()) < kHeavyFrames) {
    const auto m = socket.next_notification();
    if (!m) {
      ADD_FAILURE() << "stream stalled after " << frames.size() << " frames";
      break;
    }
    const json& params = m->at("params");
    if (m->at("method") == "job.frame")
      frames.emplace(params.at("frame").at("seq"), params.at("frame"));
    if (m->at("method") == "job.gap") {
      ++gaps;
      socket.result("job.watch", {{"id", id}, {"from_seq", first_missing(frames)}});
    }
    if (m->at("method") == "job.state") ended = params.at("state") == "succeeded";
  }
  return frames;
}

TEST_F(DaemonTest, AWatcherThatNeverReadsKeepsMemoryBoundedAndOthersAreServed) {
  start({"--workers", "1", "--stream-buffer-bytes", "262144"});
  auto reader = connect();
  // A first heavy job warms the allocator and the store, so the baseline is fair.
  const std::string warm = reader->result("job.submit", {{"scene", heavy_scene(1)}}).at("id");
  wait_for_state(*reader, warm, "succeeded");
  const long baseline = daemon->rss_kib();

  auto stalled = connect(4096);
  const std::string id = reader->result("job.submit", {{"scene", heavy_scene(2)}}).at("id");
  stalled->send_line(
      {{"jsonrpc", "2.0"}, {"id", 1}, {"method", "job.watch"}, {"params", {{"id", id}}}});
  int reader_gaps = 0;
  const auto frames = read_recovering(*reader, id, reader_gaps);
  const long after = daemon->rss_kib();

  ASSERT_EQ(static_cast<std::int64_t>(frames.size()), kHeavyFrames);
  EXPECT_EQ(frames.rbegin()->first, kHeavyFrames - 1);
  std::cerr << "RSS baseline " << baseline << " KiB, after streaming to a stalled watcher " << after
            << " KiB; the reading client had " << reader_gaps << " gap(s)\n";
  // ThreadSanitizer keeps shadow memory for everything the daemon touches and never returns it,
  // so RSS measures TSan there, not the daemon: the bound is checked in the Release run.
#if !defined(__SANITIZE_THREAD__)
  EXPECT_LT(after - baseline, 16 * 1024) << "the stalled watcher's frames were buffered";
#endif
  EXPECT_TRUE(connect()->result("server.info").contains("queued"));

  // The stalled watcher, reading at last: each frame is either delivered or inside a job.gap
  // it is told about, in order, and the end state comes last. (Whether it has gaps depends on
  // whether its live frames outran its first replay: then it is replayed from the store all along.)
  std::int64_t covered = 0;
  std::vector<json> gaps;
  std::string state;
  while (auto m = stalled->next()) {
    if (!m->contains("method")) continue;
    const json& params = m->at("params");
    if (m->at("method") == "job.frame") {
      ASSERT_EQ(params.at("frame").at("seq"), covered);
      ++covered;
    } else if (m->at("method") == "job.gap") {
      ASSERT_EQ(params.at("from_seq"), covered);
      covered = params.at("to_seq").get<std::int64_t>() + 1;
      gaps.push_back(params);
    } else if (m->at("method") == "job.state" && params.at("state") == "succeeded") {
      state = "succeeded";
      break;
    }
  }
  EXPECT_EQ(state, "succeeded");
  EXPECT_EQ(covered, kHeavyFrames);
  const std::int64_t from =
      gaps.empty() ? kHeavyFrames / 2 : gaps[0].at("from_seq").get<std::int64_t>();
  // ... and fills any gap from the store.
  stalled->result("job.watch", {{"id", id}, {"from_seq", from}});
  const auto replayed = stalled->next_notification();
  ASSERT_TRUE(replayed);
  EXPECT_EQ(replayed->at("params").at("frame"), frames.at(from));
}

TEST_F(DaemonTest, AWatcherThatDisconnectsMidStreamLeavesNothingBehind) {
  start({"--workers", "1"});
  auto client = connect();
  const std::string id = client->result("job.submit", {{"scene", long_scene()}}).at("id");
  for (int i = 0; i < 4; ++i) {
    auto watcher = connect();
    watcher->result("job.watch", {{"id", id}});
    ASSERT_TRUE(watcher->next_notification());
  }
  json info;
  for (const auto deadline = std::chrono::steady_clock::now() + 60s;
       std::chrono::steady_clock::now() < deadline; std::this_thread::sleep_for(10ms)) {
    info = client->result("server.info");  // polls for the disconnects, not a synchronization
    if (info.at("watchers") == 0 && info.at("connections") == 1) break;
  }
  EXPECT_EQ(info.at("watchers"), 0);
  EXPECT_EQ(info.at("connections"), 1);
  EXPECT_EQ(client->result("job.status", {{"id", id}}).at("state"), "running");
  client->result("job.cancel", {{"id", id}});
}

}  // namespace
}  // namespace grainstorm::server_test
