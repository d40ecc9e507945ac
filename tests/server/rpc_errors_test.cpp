#include "rpc_errors.hpp"

#include <gtest/gtest.h>

namespace grainstorm::server {
namespace {

using nlohmann::json;
using Kind = JobError::Kind;

// The whole error member a client sees, as docs/server.md lists it.
json seen(const JobError& e) {
  return protocol::rpc::error_response(nullptr, rpc_error(e)).at("error");
}

TEST(RpcErrorsTest, JobErrorsKeepTheirCodesMessagesAndData) {
  EXPECT_EQ(seen(JobError(Kind::shutting_down, "server is shutting down")),
            (json{{"code", -32007}, {"message", "server is shutting down"}}));
  EXPECT_EQ(
      seen(JobError(Kind::id_conflict, "a job with this id has another scene")),
      (json{{"code", -32006},
            {"message", "job id already used for another scene"},
            {"data", {{"path", "/id"}, {"reason", "a job with this id has another scene"}}}}));
  EXPECT_EQ(seen(JobError(Kind::queue_full, "full")),
            (json{{"code", -32002}, {"message", "Queue full"}, {"data", {{"reason", "full"}}}}));
  EXPECT_EQ(seen(JobError(Kind::unknown_job, "no job \"x\"")),
            (json{{"code", -32001},
                  {"message", "Unknown job"},
                  {"data", {{"path", "/id"}, {"reason", "no job \"x\""}}}}));
  EXPECT_EQ(
      seen(JobError(Kind::store_unwritable, "no room")),
      (json{
          {"code", -32008}, {"message", "Store unavailable"}, {"data", {{"reason", "no room"}}}}));
}

TEST(RpcErrorsTest, SceneErrorsPointUnderTheSceneParam) {
  EXPECT_EQ(seen(JobError::in_scene(Kind::invalid_scene, "/run/dt", "must be positive")),
            (json{{"code", -32602},
                  {"message", "Invalid params"},
                  {"data", {{"path", "/scene/run/dt"}, {"reason", "must be positive"}}}}));
  EXPECT_EQ(
      seen(JobError::in_scene(Kind::limit_exceeded, "/grains/count", "too many", 10)),
      (json{{"code", -32004},
            {"message", "Limit exceeded"},
            {"data", {{"path", "/scene/grains/count"}, {"reason", "too many"}, {"limit", 10}}}}));
}

TEST(RpcErrorsTest, NotFinishedCarriesTheState) {
  EXPECT_EQ(
      seen(JobError::not_finished(JobState::running, "job is running")),
      (json{{"code", -32005},
            {"message", "Job not finished"},
            {"data", {{"path", "/id"}, {"reason", "job is running"}, {"state", "running"}}}}));
}

}  // namespace
}  // namespace grainstorm::server
