#include "job_queue.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace grainstorm::server {
namespace {

std::string pop_id(JobQueue& q) {
  return q.pop([](const QueuedJob&) {}).value().id;
}

TEST(JobQueue, HighestPriorityFirstThenSubmissionOrder) {
  JobQueue q(10);
  ASSERT_TRUE(q.push({"a", 0, 1}));
  ASSERT_TRUE(q.push({"b", 5, 2}));
  ASSERT_TRUE(q.push({"c", 0, 3}));
  ASSERT_TRUE(q.push({"d", 5, 4}));
  EXPECT_EQ(pop_id(q), "b");
  EXPECT_EQ(pop_id(q), "d");
  EXPECT_EQ(pop_id(q), "a");
  EXPECT_EQ(pop_id(q), "c");
}

TEST(JobQueue, IsBoundedButRestoreIgnoresTheBound) {
  JobQueue q(1);
  EXPECT_TRUE(q.push({"a", 0, 1}));
  EXPECT_FALSE(q.push({"b", 0, 2}));
  q.restore({"c", 0, 3});
  EXPECT_EQ(q.size(), 2u);
}

TEST(JobQueue, TakeRestoreAndClose) {
  JobQueue q(4);
  q.push({"a", 0, 1});
  q.push({"b", 0, 2});
  const auto a = q.take("a");
  ASSERT_TRUE(a);
  EXPECT_FALSE(q.take("a"));
  q.restore(*a);  // back in its place: before b
  EXPECT_EQ(pop_id(q), "a");
  EXPECT_EQ(pop_id(q), "b");
  std::thread waiter([&] { EXPECT_FALSE(q.pop([](const QueuedJob&) {})); });
  q.close();
  waiter.join();
}

}  // namespace
}  // namespace grainstorm::server
