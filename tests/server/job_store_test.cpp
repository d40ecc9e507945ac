#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "sqlite_store.hpp"

namespace grainstorm::server {
namespace {

class JobStoreTest : public ::testing::Test {
 protected:
  JobStoreTest()
      : dir(std::filesystem::temp_directory_path() /
            ("grainstorm-store-" + std::to_string(getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~JobStoreTest() override { std::filesystem::remove_all(dir); }

  static JobRecord job(const std::string& id) {
    JobRecord j;
    j.id = id;
    j.name = "n";
    j.scene = "{}";
    j.steps_total = 100;
    return j;
  }

  std::filesystem::path dir;
};

TEST_F(JobStoreTest, RecordsSurviveReopening) {
  {
    SqliteStore store(dir);
    store.insert(job("a"));
    store.start("a", 10.0);
    store.add_frame("a", 0, 50, R"({"seq":0})");
    store.finish("a", JobState::succeeded, 11.0, "", R"({"steps":100})");
  }
  SqliteStore store(dir);
  const auto a = store.find("a");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->state, JobState::succeeded);
  EXPECT_EQ(a->steps_done, 50);
  EXPECT_EQ(a->frames, 1);
  EXPECT_EQ(a->attempts, 1);
  EXPECT_EQ(a->summary, R"({"steps":100})");
  EXPECT_EQ(store.frames("a", 0, 10, 1 << 20).at(0).json, R"({"seq":0})");
  EXPECT_EQ(a->order, 1);
  EXPECT_EQ(store.insert(job("b")), 2);  // the submission order goes on after reopening
}

TEST_F(JobStoreTest, RecoverRequeuesRunningJobsInSubmissionOrder) {
  SqliteStore store(dir);
  store.insert(job("a"));
  store.insert(job("b"));
  store.insert(job("c"));
  store.start("b", 1.0);
  store.start("c", 1.0);
  store.finish("c", JobState::failed, 2.0, "boom", "");
  EXPECT_TRUE(store.recover(3, 5.0).empty());
  const auto queued = store.unfinished();
  ASSERT_EQ(queued.size(), 2u);
  EXPECT_EQ(queued[0].id, "a");
  EXPECT_EQ(queued[1].id, "b");
  EXPECT_EQ(store.find("b")->state, JobState::queued);
  EXPECT_EQ(store.list(JobState::failed, 10, std::nullopt).jobs.at(0).error, "boom");
}

TEST_F(JobStoreTest, AJobFoundRunningMaxCrashesTimesIsFailedNotRunAgain) {
  SqliteStore store(dir);
  store.insert(job("a"));
  store.insert(job("b"));
  for (int crash = 1; crash <= 2; ++crash) {
    store.start("a", 1.0);
    EXPECT_TRUE(store.recover(3, 2.0).empty()) << crash;
    EXPECT_EQ(store.find("a")->state, JobState::queued);
  }
  store.start("a", 1.0);
  store.start("b", 1.0);
  EXPECT_EQ(store.recover(3, 2.0), std::vector<std::string>{"a"});
  const auto a = store.find("a");
  EXPECT_EQ(a->state, JobState::failed);
  EXPECT_EQ(a->finished_at, 2.0);
  EXPECT_NE(a->error.find("3 time(s) while running this job"), std::string::npos) << a->error;
  EXPECT_EQ(store.find("b")->state, JobState::queued);  // its first crash
}

// A job that made a checkpoint since its last start got further: the crash counts alone, so a long
// job on a daemon that dies now and then is not failed for it.
TEST_F(JobStoreTest, ACrashAfterANewCheckpointStartsTheCountAgain) {
  SqliteStore store(dir);
  store.insert(job("a"));
  for (int crash = 1; crash <= 5; ++crash) {
    store.start("a", 1.0);
    store.save_checkpoint("a", 100 * crash, crash, "state");
    EXPECT_TRUE(store.recover(3, 2.0).empty()) << crash;
  }
  const auto resumed = store.start("a", 1.0);
  ASSERT_TRUE(resumed);
  EXPECT_EQ(resumed->step, 500);
  EXPECT_EQ(store.find("a")->resumed_from_step, 500);
  EXPECT_TRUE(store.recover(3, 2.0).empty());  // no new checkpoint: the second crash in a row
  store.start("a", 1.0);
  EXPECT_EQ(store.recover(3, 2.0), std::vector<std::string>{"a"});  // the third
}

// Starting from a checkpoint keeps the frames it counts and drops the later ones.
TEST_F(JobStoreTest, StartFromACheckpointKeepsItsFrames) {
  SqliteStore store(dir);
  store.insert(job("a"));
  store.start("a", 1.0);
  for (int seq = 0; seq < 5; ++seq) store.add_frame("a", seq, 10 * (seq + 1), "{}");
  store.save_checkpoint("a", 30, 3, "state");
  const auto from = store.start("a", 2.0);
  ASSERT_TRUE(from);
  EXPECT_EQ(from->body, "state");
  EXPECT_EQ(store.frames("a", 0, 10, 1 << 20).size(), 3u);
  EXPECT_EQ(store.find("a")->steps_done, 30);
  store.finish("a", JobState::failed, 3.0, "why", "");
  EXPECT_FALSE(store.checkpoint("a"));  // only a succeeded job keeps one
}

TEST_F(JobStoreTest, ListsPageNewestFirst) {
  SqliteStore store(dir);
  for (int i = 1; i <= 5; ++i) store.insert(job("j" + std::to_string(i)));
  const auto first = store.list(std::nullopt, 2, std::nullopt);
  ASSERT_EQ(first.jobs.size(), 2u);
  EXPECT_EQ(first.jobs[0].id, "j5");
  ASSERT_TRUE(first.next);
  const auto second = store.list(std::nullopt, 2, first.next);
  EXPECT_EQ(second.jobs.at(0).id, "j3");
  const auto last = store.list(std::nullopt, 2, second.next);
  ASSERT_EQ(last.jobs.size(), 1u);
  EXPECT_EQ(last.jobs[0].id, "j1");
  EXPECT_FALSE(last.next);
  EXPECT_FALSE(store.list(std::nullopt, 5, std::nullopt).next);
}

TEST_F(JobStoreTest, FrameReadsStopAtTheirByteBudgetButReturnABigFirstFrame) {
  SqliteStore store(dir);
  store.insert(job("a"));
  for (int i = 0; i < 4; ++i) store.add_frame("a", i, i, std::string(100, 'x'));
  EXPECT_EQ(store.frames("a", 0, 64, 250).size(), 2u);
  EXPECT_EQ(store.frames("a", 1, 64, 10).size(), 1u);  // alone over the budget: still one
  EXPECT_EQ(store.frames("a", 0, 3, 1000).size(), 3u);
}

TEST_F(JobStoreTest, DeletingAndRetentionRemoveFinishedJobsWithTheirFrames) {
  SqliteStore store(dir);
  for (int i = 1; i <= 4; ++i) {
    const std::string id = "j" + std::to_string(i);
    store.insert(job(id));
    store.add_frame(id, 0, 1, "{}");
    if (i < 4) store.finish(id, JobState::succeeded, 10.0 + i, "", "{}");
  }
  EXPECT_FALSE(store.remove("j4"));  // still queued
  EXPECT_TRUE(store.remove("j2"));
  EXPECT_FALSE(store.find("j2"));
  EXPECT_TRUE(store.frames("j2", 0, 10, 1000).empty());
  EXPECT_EQ(store.prune(1), 1);  // j3 finished last and stays, j1 goes
  EXPECT_FALSE(store.find("j1"));
  EXPECT_TRUE(store.find("j3"));
  EXPECT_TRUE(store.find("j4"));
  EXPECT_EQ(store.frames("j4", 0, 10, 1000).size(), 1u);
}

// --store-max-bytes makes SQLite answer SQLITE_FULL exactly as a full disk does.
TEST_F(JobStoreTest, AFullStoreRefusesWritesWholeKeepsReadingAndTakesWritesOnceThereIsRoom) {
  SqliteStore store(dir, StoreOptions{256 * 1024, StoreOptions::Check::quick});
  store.insert(job("a"));
  store.insert(job("b"));
  const std::string frame(3000, 'f');
  std::int64_t stored = 0;
  try {
    for (;; ++stored) store.add_frame("a", stored, stored, frame);
  } catch (const StoreUnwritable& e) {
    EXPECT_NE(std::string(e.what()).find("full"), std::string::npos) << e.what();
  }
  EXPECT_GT(stored, 10);
  EXPECT_FALSE(store.health().writable);
  EXPECT_EQ(store.find("a")->frames, stored);  // the refused frame left nothing behind
  EXPECT_EQ(static_cast<std::int64_t>(store.frames("a", 0, 1000, 1 << 30).size()), stored);
  EXPECT_THROW(store.add_frame("b", 0, 0, frame), StoreUnwritable);

  store.finish("a", JobState::failed, 3.0, "", "");  // in place: it needs no new page
  EXPECT_TRUE(store.health().writable);
  EXPECT_TRUE(store.remove("a"));  // frees pages for the next writes
  for (int i = 0; i < 10; ++i) store.add_frame("b", i, i, frame);
  EXPECT_TRUE(store.health().writable);
}

TEST_F(JobStoreTest, AStoreOfTheFirstSchemaGainsTheCrashCount) {
  {
    sqlite::Database old(dir / "grainstorm.db");
    old.exec(
        "CREATE TABLE jobs (id TEXT PRIMARY KEY, ord INTEGER NOT NULL UNIQUE, priority INTEGER "
        "NOT NULL, state TEXT NOT NULL, name TEXT NOT NULL, scene TEXT NOT NULL, submitted_at "
        "REAL NOT NULL, started_at REAL, finished_at REAL, steps_done INTEGER NOT NULL DEFAULT 0, "
        "steps_total INTEGER NOT NULL, frames INTEGER NOT NULL DEFAULT 0, attempts INTEGER NOT "
        "NULL DEFAULT 0, error TEXT NOT NULL DEFAULT '', summary TEXT NOT NULL DEFAULT '')");
    old.exec(
        "INSERT INTO jobs (id, ord, priority, state, name, scene, submitted_at, steps_total) "
        "VALUES ('old', 1, 0, 'running', 'n', '{}', 1.0, 10)");
  }
  SqliteStore store(dir);
  EXPECT_TRUE(store.recover(1, 2.0) == std::vector<std::string>{"old"});
  EXPECT_EQ(store.find("old")->state, JobState::failed);
}

TEST_F(JobStoreTest, FramesPageFromASeq) {
  SqliteStore store(dir);
  store.insert(job("a"));
  for (int i = 0; i < 5; ++i) store.add_frame("a", i, i * 10, std::to_string(i));
  const auto page = store.frames("a", 2, 2, 1 << 20);
  ASSERT_EQ(page.size(), 2u);
  EXPECT_EQ(page[0].seq, 2);
  EXPECT_EQ(page[1].json, "3");
  store.start("a", 1.0);  // a new attempt starts from no frames
  EXPECT_TRUE(store.frames("a", 0, 10, 1 << 20).empty());
}

// Overwrites pages [first, first + count) of the database file with garbage.
void damage_pages(const std::filesystem::path& db, int first, int count) {
  std::fstream file(db, std::ios::in | std::ios::out | std::ios::binary);
  file.seekp(static_cast<std::streamoff>(first) * 4096);
  const std::string garbage(static_cast<std::size_t>(count) * 4096, '\xa5');
  file.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
}

TEST_F(JobStoreTest, ADamagedPageIsFoundAtOpenAndItsReadsFailWithAnErrorNotACrash) {
  {
    SqliteStore store(dir);
    store.insert(job("a"));
    // Small frames stay on the table's own pages (no overflow pages): damage there is seen.
    for (int i = 0; i < 2000; ++i) store.add_frame("a", i, i, std::string(100, 'f'));
  }  // closing checkpoints the WAL into the file
  ASSERT_GT(std::filesystem::file_size(dir / "grainstorm.db"), 60u * 4096);
  damage_pages(dir / "grainstorm.db", 40, 4);
  SqliteStore store(dir);
  EXPECT_NE(store.health().check, "ok");
  EXPECT_FALSE(store.health().check.empty());
  EXPECT_TRUE(store.find("a"));  // its row is on a page that is whole
  try {
    store.frames("a", 0, 2000, std::size_t{1} << 30);
    ADD_FAILURE() << "the damaged frames were read";
  } catch (const sqlite::Error& e) {
    EXPECT_EQ(e.code(), SQLITE_CORRUPT) << e.what();
  }
  EXPECT_EQ(SqliteStore(dir, {0, StoreOptions::Check::none}).health().check, "skipped");
}

}  // namespace
}  // namespace grainstorm::server
