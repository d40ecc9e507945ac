// Fuzzes what a connection's bytes go through: the line framer, then each line parsed, routed
// (read or write) and handled by the daemon's real methods over a real job store, as a session
// does, with job.watch reading its first frames. No worker runs, so submitted jobs stay queued.
// Every line must get a well-formed answer (or none, for notifications); an exception escaping,
// or a sanitizer report, is a bug.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "dispatcher.hpp"
#include "frame_hub.hpp"
#include "grainstorm/protocol/json_text.hpp"
#include "job_manager.hpp"
#include "job_queue.hpp"
#include "line_framer.hpp"
#include "methods.hpp"
#include "options.hpp"
#include "sqlite_store.hpp"

namespace {

namespace gs = grainstorm::server;
using nlohmann::json;

class Watcher final : public gs::Connection {
 public:
  explicit Watcher(const gs::JobStore& store) : store_(store) {}
  void watch(const std::string& job_id, std::int64_t from_seq) override {
    store_.frames(job_id, from_seq, 64, 1 << 20);
  }

 private:
  const gs::JobStore& store_;
};

// One daemon's worth of state for the whole fuzzing run, in a directory of its own.
struct Daemon {
  Daemon()
      : dir(std::filesystem::temp_directory_path() /
            ("grainstorm-rpc-fuzz-" + std::to_string(getpid()))),
        store((std::filesystem::create_directories(dir), dir), {64 << 20}),
        queue(options.queue_capacity),
        jobs(store, hub, queue, limits(), {}),
        context{jobs, options, "", [] { return std::size_t{1}; }, [] { return std::size_t{0}; },
                0.0},
        dispatcher(gs::DispatchLimits{16, 1 << 20}) {
    spdlog::set_level(spdlog::level::off);  // a log line per job: slow, and nothing to read
    gs::add_methods(dispatcher, context);
  }
  ~Daemon() {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
  }
  static gs::JobLimits limits() {
    gs::JobLimits l;
    l.max_threads = 1;
    return l;
  }

  std::filesystem::path dir;
  gs::Options options;
  gs::SqliteStore store;
  gs::FrameHub hub;
  gs::JobQueue queue;
  gs::JobManager jobs;
  gs::MethodContext context;
  gs::Dispatcher dispatcher;
};

void expect_answer(const std::string& answer) {
  const json parsed = grainstorm::protocol::parse_json_text(answer);
  const auto well_formed = [](const json& response) {
    return response.is_object() && response.value("jsonrpc", "") == "2.0" &&
           response.contains("id") && (response.contains("result") != response.contains("error"));
  };
  const bool ok = parsed.is_array()
                      ? !parsed.empty() && std::all_of(parsed.begin(), parsed.end(), well_formed)
                      : well_formed(parsed);
  if (!ok) throw std::logic_error("malformed answer: " + answer.substr(0, 200));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Daemon daemon;
  Watcher watcher(daemon.store);
  gs::LineFramer framer(1 << 16);
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  // The first byte picks where the bytes are cut in two reads, as TCP may cut them.
  const std::size_t cut = size == 0 ? 0 : data[0] % (size + 1);
  const auto on_line = [&](std::string_view line, bool oversize) {
    if (oversize) return;
    auto parsed = gs::Dispatcher::parse(line);
    if (const auto* answer = std::get_if<std::string>(&parsed)) {
      expect_answer(*answer);
      return;
    }
    daemon.dispatcher.writes(std::get<json>(parsed));
    if (const auto answer = daemon.dispatcher.handle(std::get<json>(parsed), watcher)) {
      expect_answer(*answer);
    }
  };
  framer.feed(bytes.substr(0, cut), on_line);
  framer.feed(bytes.substr(cut), on_line);
  return 0;
}
