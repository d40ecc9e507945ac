// The read-only HTTP port over real sockets: every route answers what the JSON-RPC method does,
// errors map to statuses with the same JSON error, ETags spare unchanged bodies, the event stream
// keeps job.watch's guarantees, /metrics passes promtool, and the port's limits hold.
#include <cstdio>
#include <fstream>
#include <thread>

#include "daemon_fixture.hpp"
#include "http_client.hpp"
#include "test_scene.hpp"

namespace grainstorm::server_test {
namespace {

using nlohmann::json;

class HttpTest : public DaemonTest {
 protected:
  void start_http(std::vector<std::string> args = {}) {
    args.insert(args.end(), {"--http-port", "0", "--workers", "1"});
    start(std::move(args));
  }
  unsigned short http() const { return daemon->http_port(); }
  HttpResponse get(const std::string& target, const Headers& headers = {}) const {
    return http_get(http(), target, headers);
  }
  // Submits and waits for the job's end over RPC.
  std::string finished_job(const json& scene) {
    auto rpc = connect();
    const std::string id = rpc->result("job.submit", {{"scene", scene}}).at("id");
    wait_for_state(*rpc, id, "succeeded");
    return id;
  }
};

void expect_error(const HttpResponse& response, int status, int code, const std::string& path) {
  EXPECT_EQ(response.status, status) << response.body;
  EXPECT_EQ(response.header("content-type"), "application/json");
  const json error = response.json().at("error");
  EXPECT_EQ(error.at("code"), code) << response.body;
  if (!path.empty()) {
    EXPECT_EQ(error.at("data").at("path"), path) << response.body;
  }
}

// Reads an event stream to its end: frames by seq, gaps, the states in order.
struct Events {
  std::vector<json> frames;
  std::vector<json> gaps;
  std::vector<std::string> states;
  std::vector<std::string> ids;  // the id line of each frame
};
Events read_events(HttpClient& client) {
  Events events;
  while (const auto event = client.next_event()) {
    const json data = json::parse(event->data);
    if (event->event == "frame") {
      events.frames.push_back(data);
      events.ids.push_back(event->id.value_or(""));
    } else if (event->event == "gap") {
      events.gaps.push_back(data);
    } else if (event->event == "state") {
      events.states.push_back(data.at("state"));
    } else {
      ADD_FAILURE() << "unexpected event " << event->event << ": " << event->data;
    }
  }
  return events;
}

HttpResponse open_events(HttpClient& client, const std::string& id, const Headers& headers = {}) {
  client.send_request("/v1/jobs/" + id + "/events", headers);
  const auto head = client.read_response(true);
  if (!head) return {};
  return *head;
}

TEST_F(HttpTest, TheJsonRoutesAnswerWhatTheirMethodsAnswer) {
  start_http();
  const std::string id = finished_job(tiny_scene(1, 600, 100));
  finished_job(tiny_scene(2, 400, 100));
  auto rpc = connect();

  EXPECT_EQ(get("/v1/jobs").json(), rpc->result("job.list"));
  EXPECT_EQ(get("/v1/jobs?state=succeeded&limit=1").json(),
            rpc->result("job.list", {{"state", "succeeded"}, {"limit", 1}}));
  EXPECT_EQ(get("/v1/jobs/" + id).json(), rpc->result("job.status", {{"id", id}}));
  EXPECT_EQ(get("/v1/jobs/" + id + "/result").json(), rpc->result("job.result", {{"id", id}}));
  const json info = get("/v1/info").json();
  const json rpc_info = rpc->result("server.info");
  for (const char* key : {"name", "version", "started_at", "workers", "limits", "auth"}) {
    EXPECT_EQ(info.at(key), rpc_info.at(key)) << key;
  }
  const HttpResponse health = get("/healthz");
  EXPECT_EQ(health.status, 200);
  EXPECT_EQ(health.json().at("status"), "ok");
}

TEST_F(HttpTest, FramesComeInPagesAsStored) {
  start_http();
  const std::string id = finished_job(tiny_scene(3, 1000, 100));
  auto rpc = connect();
  const Stream stored = watch_to_end(*rpc, id);
  ASSERT_EQ(stored.frames.size(), 10u);

  const json first = get("/v1/jobs/" + id + "/frames?limit=4").json();
  EXPECT_EQ(first.at("state"), "succeeded");
  EXPECT_EQ(first.at("next_seq"), 4);
  const json rest = get("/v1/jobs/" + id + "/frames?from_seq=4").json();
  EXPECT_EQ(rest.at("next_seq"), 10);
  std::vector<json> pages = first.at("frames");
  for (const json& frame : rest.at("frames")) pages.push_back(frame);
  EXPECT_EQ(pages, stored.frames);
  EXPECT_TRUE(get("/v1/jobs/" + id + "/frames?from_seq=10").json().at("frames").empty());
}

TEST_F(HttpTest, ErrorsAreTheMethodsErrorsWithTheirStatus) {
  start_http();
  auto rpc = connect();
  const std::string running = rpc->result("job.submit", {{"scene", long_scene()}}).at("id");
  expect_error(get("/v1/jobs/nope"), 404, -32001, "/id");
  expect_error(get("/v1/jobs/nope/frames"), 404, -32001, "/id");
  expect_error(get("/v1/jobs/nope/events"), 404, -32001, "/id");
  expect_error(get("/v1/jobs/" + running + "/result"), 409, -32005, "/id");
  expect_error(get("/v1/jobs?state=done"), 400, -32602, "/state");
  expect_error(get("/v1/jobs?limit=0"), 400, -32602, "/limit");
  expect_error(get("/v1/jobs?limit=ten"), 400, -32602, "/limit");
  expect_error(get("/v1/jobs?colour=red"), 400, -32602, "/colour");
  expect_error(get("/v1/jobs/" + running + "/frames?from_seq=-1"), 400, -32602, "/from_seq");
  expect_error(get("/v1/jobs/" + running + "/frames?limit=5000"), 400, -32602, "/limit");
  expect_error(get("/v1/jobs/" + running + "/events", {{"Last-Event-ID", "x"}}), 400, -32602,
               "/Last-Event-ID");
  expect_error(get("/v1/nothing"), 404, -32601, "");
  expect_error(get("/v1/jobs/%zz"), 400, -32600, "");
  rpc->result("job.cancel", {{"id", running}});
}

TEST_F(HttpTest, AnUnchangedBodyIsANotModifiedWithoutBody) {
  start_http();
  const std::string id = finished_job(tiny_scene(4, 300, 100));
  HttpClient client(http());
  const HttpResponse first = client.get("/v1/jobs");
  const std::string etag = first.header("etag");
  ASSERT_FALSE(etag.empty());
  EXPECT_EQ(first.header("cache-control"), "no-cache");
  const HttpResponse again = client.get("/v1/jobs", {{"If-None-Match", etag}});
  EXPECT_EQ(again.status, 304);
  EXPECT_TRUE(again.body.empty());
  finished_job(tiny_scene(5, 300, 100));
  const HttpResponse changed = client.get("/v1/jobs", {{"If-None-Match", etag}});
  EXPECT_EQ(changed.status, 200);
  EXPECT_NE(changed.header("etag"), etag);
  // HEAD: the head of the GET, no body.
  const HttpResponse head = client.get("/v1/jobs/" + id, {}, "HEAD");
  EXPECT_EQ(head.status, 200);
  EXPECT_EQ(head.header("content-length"), std::to_string(get("/v1/jobs/" + id).body.size()));
}

TEST_F(HttpTest, EventsReplayAFinishedJobThenEndAndResumeAfterTheLastEventId) {
  start_http();
  const std::string id = finished_job(tiny_scene(6, 1000, 100));
  auto rpc = connect();
  const Stream stored = watch_to_end(*rpc, id);

  HttpClient client(http());
  const HttpResponse head = open_events(client, id);
  EXPECT_EQ(head.status, 200);
  EXPECT_EQ(head.header("content-type"), "text/event-stream");
  const Events all = read_events(client);
  EXPECT_EQ(all.frames, stored.frames);
  for (std::size_t i = 0; i < all.ids.size(); ++i) EXPECT_EQ(all.ids[i], std::to_string(i));
  EXPECT_EQ(all.states, std::vector<std::string>{"succeeded"});
  EXPECT_TRUE(client.closed_by_peer());

  HttpClient resumed(http());
  open_events(resumed, id, {{"Last-Event-ID", "6"}});
  const Events rest = read_events(resumed);
  EXPECT_EQ(rest.frames, std::vector<json>(stored.frames.begin() + 7, stored.frames.end()));
}

TEST_F(HttpTest, EventsOfARunningJobGoLiveAndEndWithItsCancel) {
  start_http();
  auto rpc = connect();
  const std::string id =
      rpc->result("job.submit", {{"scene", tiny_scene(7, 20000000, 2000)}}).at("id");
  wait_for_frames(*rpc, id, 2);
  HttpClient client(http());
  open_events(client, id);
  std::vector<json> frames;
  while (frames.size() < 6) {  // stored ones, then live ones
    const auto event = client.next_event();
    ASSERT_TRUE(event);
    if (event->event == "frame") frames.push_back(json::parse(event->data));
  }
  rpc->result("job.cancel", {{"id", id}});
  Events rest = read_events(client);
  for (const json& frame : rest.frames) frames.push_back(frame);
  for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].at("seq"), i);
  EXPECT_EQ(rest.states.back(), "cancelled");
  const Stream stored = watch_to_end(*rpc, id);
  EXPECT_EQ(frames, stored.frames);
}

// A reader that stops reading loses frames to gaps, as on the RPC port: what it gets covers every
// frame once, each either sent or inside a gap.
TEST_F(HttpTest, ASlowEventReaderGetsGapsAndEveryFrameOnce) {
  start_http({"--stream-buffer-bytes", "8192"});
  auto rpc = connect();
  HttpClient client(http(), 4096);
  const std::string id =
      rpc->result("job.submit", {{"scene", tiny_scene(8, 3000, 1, 200)}}).at("id");
  open_events(client, id);
  wait_for_state(*rpc, id, "succeeded");
  const Events events = read_events(client);
  Stream stream{events.frames, events.gaps, events.states.back()};
  expect_every_frame_once(stream);
  EXPECT_EQ(stream.state, "succeeded");
}

TEST_F(HttpTest, MetricsPassPromtoolWhileAJobRuns) {
  start_http();
  auto rpc = connect();
  const std::string id = rpc->result("job.submit", {{"scene", long_scene()}}).at("id");
  wait_for_frames(*rpc, id, 3);
  HttpClient watcher(http());
  open_events(watcher, id);
  ASSERT_TRUE(watcher.next_event());
  const HttpResponse metrics = get("/metrics");
  EXPECT_EQ(metrics.status, 200);
  EXPECT_EQ(metrics.header("content-type"), "text/plain; version=0.0.4; charset=utf-8");
  for (const char* line : {"grainstorm_jobs{state=\"running\"} 1", "grainstorm_workers_busy 1",
                           "grainstorm_event_streams 1",
                           "grainstorm_requests_total{port=\"rpc\",method=\"job.submit\"} 1"}) {
    EXPECT_NE(metrics.body.find(std::string(line) + "\n"), std::string::npos) << line;
  }
  EXPECT_EQ(metrics.body.find("grainstorm_particle_steps_total 0\n"), std::string::npos);
  const auto file = tmp.path() / "metrics.txt";
  std::ofstream(file) << metrics.body;
  const std::string command = "promtool check metrics < " + file.string() + " 2>&1";
  FILE* promtool = popen(command.c_str(), "r");
  ASSERT_NE(promtool, nullptr);
  std::string report;
  char chunk[256];
  while (fgets(chunk, sizeof chunk, promtool) != nullptr) report += chunk;
  EXPECT_EQ(pclose(promtool), 0) << "promtool check metrics:\n" << report << metrics.body;
  rpc->result("job.cancel", {{"id", id}});
}

TEST_F(HttpTest, ThePageIsServedWholeWithItsPolicy) {
  start_http();
  const HttpResponse page = get("/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.header("content-type"), "text/html; charset=utf-8");
  EXPECT_NE(page.header("content-security-policy").find("default-src 'none'"), std::string::npos);
  EXPECT_NE(page.body.find("<svg id=\"histogram\""), std::string::npos);
  // Self-contained: no script, style sheet or image from anywhere (the policy forbids it too).
  for (const char* load :
       {"<script src", "rel=\"stylesheet", "src=\"http", "href=\"http", "url(http"}) {
    EXPECT_EQ(page.body.find(load), std::string::npos) << load;
  }
}

TEST_F(HttpTest, TheReadOnlyPortRefusesOtherMethodsBodiesAndHugeHeaders) {
  start_http();
  HttpClient post(http());
  const HttpResponse refused = post.get("/v1/jobs", {}, "POST");
  expect_error(refused, 405, -32600, "");
  EXPECT_EQ(refused.header("allow"), "GET, HEAD");

  HttpClient body(http());
  body.send_raw("GET /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n\r\nhello");
  const auto with_body = body.read_response();
  ASSERT_TRUE(with_body);
  expect_error(*with_body, 413, -32600, "");
  EXPECT_TRUE(body.closed_by_peer());

  HttpClient huge(http());
  huge.send_raw("GET /v1/jobs HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(9000, 'a') +
                "\r\n\r\n");
  const auto too_big = huge.read_response();
  ASSERT_TRUE(too_big);
  expect_error(*too_big, 431, -32004, "");
  EXPECT_TRUE(huge.closed_by_peer());

  HttpClient garbage(http());
  garbage.send_raw("NOT HTTP AT ALL\r\n\r\n");
  const auto bad = garbage.read_response();
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_EQ(get("/healthz").status, 200) << "the port goes on serving";
}

TEST_F(HttpTest, IdleConnectionsCloseAndTheLimitsOnConnectionsAndStreamsHold) {
  start_http({"--request-timeout", "1", "--http-max-connections", "2", "--http-max-streams", "1"});
  HttpClient idle(http());
  EXPECT_TRUE(idle.closed_by_peer()) << "an idle connection is closed after --request-timeout";
  // The timeout closes the socket before the session lets go of its slot: wait for that. A
  // connection the server closes frees its slot first, so the probe's own is free once it ends.
  for (;;) {
    HttpClient probe(http());
    const HttpResponse metrics = probe.get("/metrics", {{"Connection", "close"}});
    EXPECT_TRUE(probe.closed_by_peer());
    if (metrics.body.find("grainstorm_connections{port=\"http\"} 1\n") != std::string::npos) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  HttpClient one(http());
  HttpClient two(http());
  EXPECT_EQ(one.get("/healthz").status, 200);
  EXPECT_EQ(two.get("/healthz").status, 200);
  HttpClient three(http());
  const auto refused = three.read_response();
  ASSERT_TRUE(refused);
  expect_error(*refused, 503, -32004, "");
}

TEST_F(HttpTest, EventStreamsAreBoundedAndASlotFreesWhenAClientLeaves) {
  start_http({"--http-max-streams", "1"});
  auto rpc = connect();
  const std::string id = rpc->result("job.submit", {{"scene", long_scene()}}).at("id");
  auto first = std::make_unique<HttpClient>(http());
  EXPECT_EQ(open_events(*first, id).status, 200);
  expect_error(get("/v1/jobs/" + id + "/events"), 429, -32004, "");
  first.reset();
  // The stream notices the client left (its read ends) and frees the slot: wait for that event.
  while (get("/metrics").body.find("grainstorm_event_streams 0\n") == std::string::npos) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  HttpClient second(http());
  EXPECT_EQ(open_events(second, id).status, 200);
  rpc->result("job.cancel", {{"id", id}});
  EXPECT_EQ(read_events(second).states.back(), "cancelled");
}

}  // namespace
}  // namespace grainstorm::server_test
