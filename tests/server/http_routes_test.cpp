// The HTTP port's pure parts: request targets, routes, the error mapping, the event stream's
// frames and the metrics' text.
#include "http_routes.hpp"

#include <gtest/gtest.h>

#include "grainstorm/protocol/rpc.hpp"
#include "metrics.hpp"
#include "notifications.hpp"

namespace grainstorm::server {
namespace {

namespace rpc = protocol::rpc;

TEST(HttpTarget, PathAndQueryAreSplitAndDecoded) {
  const auto target = parse_target("/v1/jobs/a%2Eb?state=running&limit=5&note=two+words&flag");
  ASSERT_TRUE(target);
  EXPECT_EQ(target->path, "/v1/jobs/a.b");
  EXPECT_EQ(target->query.at("state"), "running");
  EXPECT_EQ(target->query.at("limit"), "5");
  EXPECT_EQ(target->query.at("note"), "two words");
  EXPECT_EQ(target->query.at("flag"), "");
}

TEST(HttpTarget, MalformedTargetsAreRefused) {
  EXPECT_FALSE(parse_target(""));
  EXPECT_FALSE(parse_target("v1/jobs"));
  EXPECT_FALSE(parse_target("/v1/jobs/%zz"));
  EXPECT_FALSE(parse_target("/v1/jobs/%4"));
  EXPECT_FALSE(parse_target("/v1/jobs?limit=%"));
}

TEST(HttpRoutes, RoutesAreAFixedSetForTheMetrics) {
  EXPECT_EQ(HttpRoutes::route_of("/v1/jobs"), "/v1/jobs");
  EXPECT_EQ(HttpRoutes::route_of("/v1/jobs/x"), "/v1/jobs/{id}");
  EXPECT_EQ(HttpRoutes::route_of("/v1/jobs/x/frames"), "/v1/jobs/{id}/frames");
  EXPECT_EQ(HttpRoutes::route_of("/v1/jobs/x/events"), "/v1/jobs/{id}/events");
  EXPECT_EQ(HttpRoutes::route_of("/v1/jobs/x/other"), "other");
  EXPECT_EQ(HttpRoutes::route_of("/anything/a/client/makes/up"), "other");
}

TEST(HttpRoutes, TheLastEventIdResumesAfterItsFrame) {
  const auto target = parse_target("/v1/jobs/j1/events?from_seq=3");
  ASSERT_TRUE(target);
  EXPECT_EQ(HttpRoutes::events(*target, std::nullopt)->from_seq, 3);
  EXPECT_EQ(HttpRoutes::events(*target, "41")->from_seq, 42);
  EXPECT_EQ(HttpRoutes::events(*target, "41")->job_id, "j1");
  EXPECT_THROW(HttpRoutes::events(*target, "-1"), rpc::Error);
  EXPECT_THROW(HttpRoutes::events(*target, "4x"), rpc::Error);
  EXPECT_FALSE(HttpRoutes::events(*parse_target("/v1/jobs/j1"), std::nullopt));
}

TEST(HttpRoutes, ErrorCodesMapToStatuses) {
  EXPECT_EQ(http_status(rpc::code::unknown_job), 404u);
  EXPECT_EQ(http_status(rpc::code::method_not_found), 404u);
  EXPECT_EQ(http_status(rpc::code::invalid_params), 400u);
  EXPECT_EQ(http_status(rpc::code::job_not_finished), 409u);
  EXPECT_EQ(http_status(rpc::code::limit_exceeded), 429u);
  EXPECT_EQ(http_status(rpc::code::store_unavailable), 503u);
  EXPECT_EQ(http_status(rpc::code::internal_error), 500u);
  const HttpReply reply = error_reply(rpc::invalid_params("/limit", "too big"));
  EXPECT_EQ(reply.status, 400u);
  EXPECT_EQ(nlohmann::json::parse(reply.body).at("error").at("data").at("path"), "/limit");
}

TEST(Notifications, AFrameLineGivesBackItsFrameAsSpliced) {
  const std::string frame = R"({"seq":7,"step":700,"x":"a \"quoted\" id"})";
  for (const std::string id : {"j-1", "id with \"quotes\""}) {
    EXPECT_EQ(frame_of(*frame_line(id, frame), id), frame) << id;
  }
}

TEST(Metrics, AHistogramWritesCumulativeBucketsSumAndCount) {
  Histogram histogram({1, 10});
  for (const double v : {0.5, 1.0, 5.0, 50.0}) histogram.observe(v);
  std::string out;
  histogram.write(out, "h", "port=\"x\"");
  EXPECT_EQ(out,
            "h_bucket{port=\"x\",le=\"1\"} 2\n"
            "h_bucket{port=\"x\",le=\"10\"} 3\n"
            "h_bucket{port=\"x\",le=\"+Inf\"} 4\n"
            "h_sum{port=\"x\"} 56.5\n"
            "h_count{port=\"x\"} 4\n");
}

TEST(Metrics, CountersAndRatesAreWrittenWithTheirFamilies) {
  Metrics metrics;
  metrics.set_workers(2);
  metrics.particle_steps(1, 3000, 0.5);
  metrics.particle_steps(1, 1000, 0.5);
  metrics.frame_stored(0.0003);
  metrics.request("rpc", "job.status", 0.002);
  std::string out;
  metrics.write(out);
  for (const char* line :
       {"# TYPE grainstorm_particle_steps_total counter\n",
        "grainstorm_particle_steps_total 4000\n", "grainstorm_frames_stored_total 1\n",
        "grainstorm_frame_write_seconds_bucket{le=\"0.00025\"} 0\n",
        "grainstorm_frame_write_seconds_bucket{le=\"0.0005\"} 1\n",
        "grainstorm_worker_particle_steps_per_second{worker=\"0\"} 0\n",
        "grainstorm_worker_particle_steps_per_second{worker=\"1\"} 2000\n",
        "grainstorm_requests_total{port=\"rpc\",method=\"job.status\"} 1\n",
        "grainstorm_request_duration_seconds_bucket{port=\"rpc\",method=\"job."
        "status\",le=\"0.0025\"} 1\n"}) {
    EXPECT_NE(out.find(line), std::string::npos) << line << out;
  }
  metrics.worker_idle(1);
  out.clear();
  metrics.write(out);
  EXPECT_NE(out.find("grainstorm_worker_particle_steps_per_second{worker=\"1\"} 0\n"),
            std::string::npos);
}

}  // namespace
}  // namespace grainstorm::server
