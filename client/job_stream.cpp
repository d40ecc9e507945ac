#include "job_stream.hpp"

#include <iostream>
#include <map>

#include "grainstorm/protocol/frame_read.hpp"
#include "grainstorm/protocol/rpc.hpp"
#include "human_output.hpp"
#include "progress_bar.hpp"

namespace grainstorm::client {

namespace {

using nlohmann::json;

bool terminal(const std::string& state) {
  return state != "queued" && state != "running";
}

class FramePrinter {
 public:
  FramePrinter(bool as_json, std::int64_t steps) : json_(as_json), bar_(steps) {}

  void frame(const json& f) {
    bar_.clear();
    std::cout << (json_ ? f.dump() : frame_line(protocol::frame_from_json(f))) << '\n'
              << std::flush;
    bar_.draw(f.at("step").get<std::int64_t>());
  }

  void end(const json& result) {
    bar_.clear();
    if (json_) {
      std::cout << result.dump() << '\n';
      if (result.contains("error"))
        std::cerr << "job failed: " << result.at("error").get<std::string>() << '\n';
    } else {
      print_result(std::cout, result);
    }
    std::cout << std::flush;
  }

 private:
  bool json_;
  ProgressBar bar_;
};

}  // namespace

void print_result(std::ostream& out, const json& result) {
  if (result.contains("summary")) {
    print_summary(out, protocol::summary_from_json(result.at("summary")));
  }
  out << std::flush;
  const std::string id = result.at("id");
  const std::string state = result.at("state");
  if (state == "failed") {
    std::cerr << "job " << id << " failed: " << result.value("error", "") << '\n';
  } else if (state == "cancelled" && !result.contains("summary")) {
    std::cerr << "job " << id << " was cancelled before it ran\n";
  } else if (state == "cancelled") {
    std::cerr << "job " << id << " cancelled at step "
              << result.at("summary").at("steps").get<std::int64_t>() << '\n';
  }
}

std::string follow_job(RpcClient& client, const std::string& id, std::int64_t from_seq,
                       bool as_json) {
  const json status = client.call("job.status", {{"id", id}});
  if (!as_json && status.at("state") == "queued") {
    std::cerr << "job " << id << " is queued: waiting for a worker\n";
  }
  FramePrinter printer(as_json, status.at("progress").at("steps").get<std::int64_t>());
  std::int64_t next = from_seq;        // the next frame to print
  std::map<std::int64_t, json> ahead;  // frames that came before a missing one
  client.call("job.watch", {{"id", id}, {"from_seq", next}});
  for (;;) {
    const json message = client.next_notification();
    const json& params = message.at("params");
    if (params.value("id", "") != id) continue;
    const std::string method = message.at("method");
    if (method == "job.frame") {
      const json& f = params.at("frame");
      const std::int64_t seq = f.at("seq");
      if (seq >= next) ahead.emplace(seq, f);
      for (auto it = ahead.begin(); it != ahead.end() && it->first == next; it = ahead.erase(it)) {
        printer.frame(it->second);
        ++next;
      }
    } else if (method == "job.error") {
      // The server could not read the rest of the stream: as an error answer would say it.
      throw protocol::rpc::error_from(params.at("error"));
    } else if (method == "job.gap") {
      client.call("job.watch", {{"id", id}, {"from_seq", next}});
    } else if (method == "job.state" && terminal(params.at("state"))) {
      // An end state may overtake frames still to be replayed after a gap: compare with the store.
      const auto stored = client.call("job.status", {{"id", id}}).at("progress").at("frames");
      if (next < stored.get<std::int64_t>()) {
        client.call("job.watch", {{"id", id}, {"from_seq", next}});
        continue;
      }
      printer.end(client.call("job.result", {{"id", id}}));
      return params.at("state");
    }
  }
}

}  // namespace grainstorm::client
