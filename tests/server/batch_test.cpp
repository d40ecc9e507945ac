// Server-side batches: batch.submit expands a sweep grid into one job per run; batch.status
// counts them; batch.result and batch.runs give what `grainstorm sweep` writes, so that
// `grainstorm sweep --server` writes the files of the local sweep, bit for bit but for wall times.

#include <fstream>
#include <sstream>

#include "cli_process.hpp"
#include "daemon_fixture.hpp"
#include "test_scene.hpp"

namespace grainstorm::server_test {
namespace {

using nlohmann::json;

const json kBase = {{"name", "tiny"},
                    {"grains", {{"count", 20}}},
                    {"effects",
                     {{"gravity", json::object()},
                      {"splash_floor", json::object()},
                      {"field", {{"levitation_charge", 5}}},
                      {"charging", json::object()},
                      {"levitation_removal", json::object()}}},
                    {"run", {{"steps", 600}, {"warmup_steps", 200}}},
                    {"output", {{"every", 50}}}};

std::string without_column(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line, out;
  std::size_t skip = std::string::npos;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    if (skip == std::string::npos)
      skip = std::find(cells.begin(), cells.end(), name) - cells.begin();
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (i != skip) out += cells[i] + ",";
    out += "\n";
  }
  return out;
}

// A sweep's files with what says how long and where it ran taken out.
std::map<std::string, std::string> sweep_files(const cli_test::Scratch& s, const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const char* f : {"points.csv", "points.json", "fits.json"}) files[f] = s.read(dir + "/" + f);
  files["runs.csv"] = without_column(s.read(dir + "/runs.csv"), "wall_seconds");
  for (const std::string& line : cli_test::lines(s.read(dir + "/runs.jsonl"))) {
    json run = json::parse(line);
    run.erase("wall_seconds");
    files["runs.jsonl"] += run.dump() + "\n";
  }
  json how = json::parse(s.read(dir + "/sweep.json"));
  for (const char* key : {"wall_seconds", "jobs", "batch", "server"}) how.erase(key);
  files["sweep.json"] = how.dump();
  return files;
}

TEST_F(DaemonTest, SweepOnTheServerWritesTheFilesOfTheLocalSweep) {
  start({"--workers", "2"});
  const cli_test::Scratch s;
  const std::string base = s.write("base.json", kBase.dump()).string();
  const std::vector<std::string> grid{"--layers", "0.3,0.5",     "--qstar", "5,10",
                                      "--rule",   "share,erase", "--seeds", "2"};
  std::vector<std::string> local{"sweep", base, "--out", (s.dir() / "local").string(), "-j", "2"};
  local.insert(local.end(), grid.begin(), grid.end());
  const auto here = cli_test::run(s, local);
  ASSERT_EQ(here.exit_code, 0) << here.err;
  std::vector<std::string> remote{"sweep",    base,
                                  "--out",    (s.dir() / "remote").string(),
                                  "--server", "127.0.0.1:" + std::to_string(daemon->port())};
  remote.insert(remote.end(), grid.begin(), grid.end());
  const auto there = cli_test::run(s, remote);
  ASSERT_EQ(there.exit_code, 0) << there.err;
  const auto a = sweep_files(s, "local");
  const auto b = sweep_files(s, "remote");
  for (const auto& [name, text] : a) EXPECT_EQ(b.at(name), text) << name;
  EXPECT_EQ(cli_test::lines(a.at("runs.csv")).size(), 1u + 16u);
  EXPECT_NE(there.err.find("16 succeeded"), std::string::npos) << there.err;
}

TEST_F(DaemonTest, BatchSubmitStatusResultAndCancel) {
  start({"--workers", "1"});
  auto client = connect();
  const json grid = {{"layers", {0.3, 0.5}}, {"seeds", 2}};
  const json submitted =
      client->result("batch.submit", {{"scene", kBase}, {"grid", grid}, {"id", "grid-a"}});
  EXPECT_EQ(submitted.at("id"), "grid-a");
  EXPECT_EQ(submitted.at("runs"), 4);
  EXPECT_TRUE(submitted.at("created").get<bool>());
  // The same id with the same scene and grid is the same batch; with another grid a conflict.
  EXPECT_FALSE(client->result("batch.submit", {{"scene", kBase}, {"grid", grid}, {"id", "grid-a"}})
                   .at("created")
                   .get<bool>());
  EXPECT_EQ(
      client->call("batch.submit", {{"scene", kBase}, {"grid", {{"seeds", 3}}}, {"id", "grid-a"}})
          .at("error")
          .at("code"),
      -32006);
  for (int i = 0; i < 4; ++i) wait_for_state(*client, "grid-a-" + std::to_string(i), "succeeded");
  const json status = client->result("batch.status", {{"id", "grid-a"}});
  EXPECT_EQ(status.at("states").at("succeeded"), 4);
  EXPECT_TRUE(status.at("finished").get<bool>());
  EXPECT_EQ(status.at("progress").at("fraction"), 1.0);
  const json result = client->result("batch.result", {{"id", "grid-a"}});
  EXPECT_EQ(result.at("succeeded"), 4);
  EXPECT_EQ(result.at("points").size(), 2u);
  EXPECT_EQ(result.at("points")[0].at("runs"), 2);
  EXPECT_EQ(cli_test::lines(result.at("runs_csv")).size(), 5u);
  const json page = client->result("batch.runs", {{"id", "grid-a"}, {"from", 1}, {"limit", 2}});
  ASSERT_EQ(page.at("runs").size(), 2u);
  EXPECT_EQ(page.at("runs")[0].at("index"), 1);
  EXPECT_EQ(page.at("next"), 3);

  // Long runs: cancelled whether queued or running, and the result says which ended how.
  json long_base = kBase;
  long_base["run"]["steps"] = 20000000;
  long_base["output"]["every"] = 100000;
  const json b = client->result("batch.submit", {{"scene", long_base}, {"grid", {{"seeds", 3}}}});
  const std::string id = b.at("id");
  wait_for_state(*client, id + "-0", "running");
  EXPECT_EQ(client->call("batch.result", {{"id", id}}).at("error").at("code"), -32005);
  client->result("batch.cancel", {{"id", id}});
  for (int i = 0; i < 3; ++i) wait_for_state(*client, id + "-" + std::to_string(i), "cancelled");
  const json cancelled = client->result("batch.result", {{"id", id}});
  EXPECT_EQ(cancelled.at("succeeded"), 0);
  EXPECT_EQ(cancelled.at("failed").size(), 3u);
  EXPECT_EQ(cancelled.at("failed")[0].at("state"), "cancelled");
  EXPECT_TRUE(cancelled.at("points").empty());
}

TEST_F(DaemonTest, BadGridsAreRefusedWithTheirPathAndNothingIsQueued) {
  start({"--workers", "1", "--queue-limit", "10"});
  auto client = connect();
  const auto error = [&](const json& grid) {
    return client->call("batch.submit", {{"scene", kBase}, {"grid", grid}}).at("error");
  };
  EXPECT_EQ(error({{"rule", {"share", "spread"}}}).at("data").at("path"), "/grid/rule/1");
  EXPECT_EQ(error({{"depth", {1}}}).at("data").at("path"), "/grid/depth");
  const json huge = error({{"layers", {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}}, {"seeds", 100000}});
  EXPECT_EQ(huge.at("code"), -32004);
  EXPECT_EQ(huge.at("data").at("path"), "/grid");
  EXPECT_EQ(error({{"seeds", 11}}).at("code"), -32002);  // more runs than the queue's room
  const json invalid = error({{"qstar", {-1}}});
  EXPECT_EQ(invalid.at("code"), -32602);
  EXPECT_EQ(invalid.at("data").at("path"), "/scene/effects/field/levitation_charge");
  json with_trajectory = kBase;
  with_trajectory["output"]["trajectory"] = {{"every", 100}};
  const json trajectory =
      client->call("batch.submit", {{"scene", with_trajectory}, {"grid", {{"seeds", 2}}}});
  EXPECT_EQ(trajectory.at("error").at("data").at("path"), "/scene/output/trajectory");
  EXPECT_EQ(client->call("batch.status", {{"id", "b-none"}}).at("error").at("code"), -32001);
  EXPECT_TRUE(client->result("job.list").at("jobs").empty());
}

}  // namespace
}  // namespace grainstorm::server_test
