#include "job_store.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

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

  static JobRecord job(const std::string& id, std::int64_t order) {
    JobRecord j;
    j.id = id;
    j.order = order;
    j.name = "n";
    j.scene = "{}";
    j.steps_total = 100;
    return j;
  }

  std::filesystem::path dir;
};

TEST_F(JobStoreTest, RecordsSurviveReopening) {
  {
    JobStore store(dir);
    store.insert(job("a", 1));
    store.start("a", 10.0);
    store.add_frame("a", 0, 50, R"({"seq":0})");
    store.finish("a", JobState::succeeded, 11.0, "", R"({"steps":100})");
  }
  JobStore store(dir);
  const auto a = store.find("a");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->state, JobState::succeeded);
  EXPECT_EQ(a->steps_done, 50);
  EXPECT_EQ(a->frames, 1);
  EXPECT_EQ(a->attempts, 1);
  EXPECT_EQ(a->summary, R"({"steps":100})");
  EXPECT_EQ(store.frames("a", 0, 10).at(0).json, R"({"seq":0})");
  EXPECT_EQ(store.next_order(), 2);
}

TEST_F(JobStoreTest, RecoverRequeuesRunningJobsInSubmissionOrder) {
  JobStore store(dir);
  store.insert(job("b", 2));
  store.insert(job("a", 1));
  store.insert(job("c", 3));
  store.start("b", 1.0);
  store.start("c", 1.0);
  store.finish("c", JobState::failed, 2.0, "boom", "");
  const auto queued = store.recover();
  ASSERT_EQ(queued.size(), 2u);
  EXPECT_EQ(queued[0].id, "a");
  EXPECT_EQ(queued[1].id, "b");
  EXPECT_EQ(store.find("b")->state, JobState::queued);
  EXPECT_EQ(store.list(JobState::failed, 10).at(0).error, "boom");
}

TEST_F(JobStoreTest, FramesPageFromASeq) {
  JobStore store(dir);
  store.insert(job("a", 1));
  for (int i = 0; i < 5; ++i) store.add_frame("a", i, i * 10, std::to_string(i));
  const auto page = store.frames("a", 2, 2);
  ASSERT_EQ(page.size(), 2u);
  EXPECT_EQ(page[0].seq, 2);
  EXPECT_EQ(page[1].json, "3");
  store.start("a", 1.0);  // a new attempt starts from no frames
  EXPECT_TRUE(store.frames("a", 0, 10).empty());
}

}  // namespace
}  // namespace grainstorm::server
