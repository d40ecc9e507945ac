// Backpressure: a watcher that never reads costs bounded memory and nobody else is slowed;
// one that disconnects leaves nothing behind.
#include <thread>

#include "daemon_fixture.hpp"
#include "test_scene.hpp"

namespace grainstorm::server_test {
namespace {

using nlohmann::json;

// Frames of about 100 KB (a 5000-bin histogram) every step: 1500 frames, about 150 MB in all.
json heavy_scene(std::uint64_t seed) { return tiny_scene(seed, 1500, 1, 5000); }

TEST_F(DaemonTest, AWatcherThatNeverReadsKeepsMemoryBoundedAndOthersAreServed) {
  start({"--workers", "1", "--stream-buffer-bytes", "262144"});
  auto reader = connect();
  // A first heavy job warms the allocator and the store, so the baseline is fair.
  const std::string warm = reader->result("job.submit", {{"scene", heavy_scene(1)}}).at("id");
  EXPECT_EQ(watch_to_end(*reader, warm).state, "succeeded");
  const long baseline = daemon->rss_kib();

  auto stalled = connect(4096);
  const std::string id = reader->result("job.submit", {{"scene", heavy_scene(2)}}).at("id");
  stalled->send_line({{"jsonrpc", "2.0"}, {"id", 1}, {"method", "job.watch"},
                      {"params", {{"id", id}}}});
  const Stream stream = watch_to_end(*reader, id);
  const long after = daemon->rss_kib();

  EXPECT_EQ(stream.state, "succeeded");
  ASSERT_EQ(stream.frames.size(), 1500u);
  for (std::size_t i = 0; i < stream.frames.size(); ++i) {
    ASSERT_EQ(stream.frames[i].at("seq"), static_cast<std::int64_t>(i));
  }
  std::cerr << "RSS baseline " << baseline << " KiB, after streaming to a stalled watcher "
            << after << " KiB\n";
  EXPECT_LT(after - baseline, 48 * 1024) << "the stalled watcher's frames were buffered";
  EXPECT_TRUE(connect()->result("server.info").contains("queued"));

  // The stalled watcher, reading at last: some frames, a gap it is told about, the end state.
  const Stream late = [&] {
    Stream s;
    while (auto m = stalled->next(5s)) {
      if (!m->contains("method")) continue;
      if (m->at("method") == "job.frame") s.frames.push_back(m->at("params").at("frame"));
      if (m->at("method") == "job.gap") s.gaps.push_back(m->at("params"));
      if (m->at("method") == "job.state" && m->at("params").at("state") == "succeeded") {
        s.state = "succeeded";
        break;
      }
    }
    return s;
  }();
  EXPECT_EQ(late.state, "succeeded");
  ASSERT_EQ(late.gaps.size(), 1u);
  const std::int64_t from = late.gaps[0].at("from_seq");
  EXPECT_EQ(from, static_cast<std::int64_t>(late.frames.size()));
  EXPECT_EQ(late.gaps[0].at("to_seq"), 1499);
  // ... and fills it from the store.
  stalled->result("job.watch", {{"id", id}, {"from_seq", from}});
  const auto replayed = stalled->next_notification();
  ASSERT_TRUE(replayed);
  EXPECT_EQ(replayed->at("params").at("frame"), stream.frames.at(static_cast<std::size_t>(from)));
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
  for (int i = 0; i < 200; ++i) {
    info = client->result("server.info");
    if (info.at("watchers") == 0 && info.at("connections") == 1) break;
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(info.at("watchers"), 0);
  EXPECT_EQ(info.at("connections"), 1);
  EXPECT_EQ(client->result("job.status", {{"id", id}}).at("state"), "running");
  client->result("job.cancel", {{"id", id}});
}

}  // namespace
}  // namespace grainstorm::server_test
