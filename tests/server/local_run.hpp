// `grainstorm run` of a scene, what a daemon's job of that scene must equal bit for bit, and the
// comparison of a succeeded job with it.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_process.hpp"
#include "rpc_socket.hpp"

namespace grainstorm::server_test {

inline nlohmann::json without_wall_time(nlohmann::json summary) {
  summary.erase("wall_seconds");
  summary.erase("particle_steps_per_second");
  return summary;
}

struct LocalRun {
  std::vector<nlohmann::json> frames;
  nlohmann::json summary;  // without its wall time
};

inline LocalRun run_locally(const cli_test::Scratch& scratch, const nlohmann::json& scene) {
  const auto file = scratch.write(scene.at("name").get<std::string>() + ".json", scene.dump());
  const auto o = cli_test::run(scratch, {"run", file.string(), "--json"});
  EXPECT_EQ(o.exit_code, 0) << o.err;
  LocalRun local;
  for (const std::string& line : cli_test::lines(o.out))
    local.frames.push_back(nlohmann::json::parse(line));
  local.summary = without_wall_time(local.frames.back().at("summary"));
  local.frames.pop_back();
  return local;
}

// The job's summary and stored frames (json == compares doubles exactly: equal bits).
inline void expect_same_as_local(RpcSocket& client, const std::string& id, const LocalRun& local) {
  const nlohmann::json result = client.result("job.result", {{"id", id}});
  ASSERT_EQ(result.at("state"), "succeeded") << id << ": " << result.dump();
  EXPECT_EQ(without_wall_time(result.at("summary")), local.summary) << id;
  const Stream stored = watch_to_end(client, id);
  ASSERT_EQ(stored.frames.size(), local.frames.size()) << id;
  for (std::size_t i = 0; i < stored.frames.size(); ++i)
    ASSERT_EQ(stored.frames[i], local.frames[i]) << id << " frame " << i;
}

}  // namespace grainstorm::server_test
