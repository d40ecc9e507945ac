#include "options.hpp"

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "grainstorm/protocol/checkpoint_interval.hpp"

namespace grainstorm::server {

namespace {

void add_seconds(CLI::App& app, const std::string& flag, std::chrono::seconds& value,
                 const std::string& help) {
  app.add_option_function<std::int64_t>(
         flag, [&value](std::int64_t s) { value = std::chrono::seconds(s); }, help)
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{86400}))
      ->default_str(std::to_string(value.count()));
}

}  // namespace

void add_options(CLI::App& app, Options& o) {
  app.add_option("--listen", o.listen, "Address to listen on (loopback unless you mean it)")
      ->capture_default_str();
  app.add_option("--port", o.port, "JSON-RPC TCP port; 0 picks a free one (printed on stdout)")
      ->capture_default_str();
  app.add_option("--workers", o.workers, "Simulation worker threads (0: hardware threads)")
      ->capture_default_str();
  app.add_option("--io-threads", o.io_threads, "Threads serving connections")
      ->check(CLI::Range(1u, 64u))
      ->capture_default_str();
  app.add_option("--request-threads", o.request_threads,
                 "Threads running requests and store reads, one per connection at a time")
      ->check(CLI::Range(1u, 64u))
      ->capture_default_str();
  app.add_option("--data", o.data, "Directory of the job store (SQLite, created if missing)")
      ->capture_default_str();
  app.add_option("--token-file", o.token_file,
                 "File holding a shared token that job.submit and job.cancel must present")
      ->check(CLI::ExistingFile);
  app.add_option("--max-connections", o.max_connections, "Open connections at most")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--queue-limit", o.queue_capacity, "Queued jobs at most; more is 'queue full'")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-line-bytes", o.session.max_line_bytes, "Longest request line accepted")
      ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30))
      ->capture_default_str();
  app.add_option("--max-batch", o.dispatch.max_batch, "Requests in one batch at most")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-answer-bytes", o.dispatch.max_answer_bytes,
                 "Answers to one batch at most; its later requests are refused (-32004)")
      ->check(CLI::Range(std::size_t{4096}, std::size_t{1} << 30))
      ->capture_default_str();
  app.add_option("--stream-buffer-bytes", o.session.stream_buffer_bytes,
                 "Bytes queued to one slow client before its frames are dropped (job.gap)")
      ->check(CLI::Range(std::size_t{4096}, std::size_t{1} << 30))
      ->capture_default_str();
  add_seconds(app, "--request-timeout", o.session.request_timeout,
              "Seconds a request line may take from its first byte to its end");
  add_seconds(app, "--idle-timeout", o.session.idle_timeout,
              "Seconds a connection may stay without a request, a watch or anything to send");
  add_seconds(app, "--write-timeout", o.session.write_timeout,
              "Seconds a write to a client may go without progress before it is closed");
  app.add_option("--max-watches", o.session.max_watches, "Jobs one connection may watch at once")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-grains", o.jobs.max_grains, "Largest scene accepted, in grains")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-steps", o.jobs.max_steps, "Longest run accepted, in steps")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-job-threads", o.jobs.max_threads,
                 "Largest run.threads accepted (0: the hardware threads)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--max-frame-bytes", o.jobs.max_frame_bytes,
                 "Largest frame a scene may produce, by its histogram bins and profile slices")
      ->check(CLI::Range(std::int64_t{4096}, std::int64_t{1} << 30))
      ->capture_default_str();
  app.add_option("--max-job-bytes", o.jobs.max_job_bytes,
                 "Most bytes of frames one job may store (frames x their largest size)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-crashes", o.policy.max_crashes,
                 "Times a job may be found running after the daemon died before it is failed")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--checkpoint-every", o.policy.checkpoint_every,
                 "Checkpoint running jobs every N steps, or every T seconds of their run with 'Ts'")
      ->check([](const std::string& text) {
        try {
          protocol::CheckpointInterval::parse(text);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      })
      ->capture_default_str();
  app.add_option("--keep-finished", o.policy.keep_finished,
                 "Finished jobs kept, the latest to finish (older ones are deleted); 0: all")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--store-max-bytes", o.store.max_bytes,
                 "Largest the job store may grow; 0: what the disk holds")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--store-check", o.store.check, "Check of the store at start: quick, full, none")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, StoreOptions::Check>{{"quick", StoreOptions::Check::quick},
                                                     {"full", StoreOptions::Check::full},
                                                     {"none", StoreOptions::Check::none}}))
      ->default_str("quick");
  app.add_option("--store", o.store_url,
                 "postgresql://... : a PostgreSQL job store shared with other daemons (a fleet); "
                 "empty: SQLite in --data")
      ->check([](const std::string& url) {
        return url.empty() || url.starts_with("postgresql://") || url.starts_with("postgres://")
                   ? std::string()
                   : std::string("expected a postgresql:// URI");
      });
  app.add_option("--lease", o.lease_seconds,
                 "Seconds a fleet daemon's claim on a job holds without a heartbeat; a job whose "
                 "daemon died runs again elsewhere after it")
      ->check(CLI::Range(1.0, 3600.0))
      ->capture_default_str();
  app.add_option("--name", o.name,
                 "This daemon's name in a fleet, unique among its live daemons (default: "
                 "HOST:DATA); a daemon started under a name takes over the jobs it left running");
  app.add_flag("--no-listen", o.no_listen,
               "Open no port: a worker of a fleet that other daemons answer clients for");
  app.add_option("--http-port", o.http_port,
                 "Read-only HTTP port: JSON API, SSE, /metrics and the dashboard (off unless "
                 "given; 0 picks a free one, printed on stdout)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--http-max-connections", o.http.max_connections,
                 "Open HTTP connections at most, event streams apart")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--http-max-streams", o.http.max_event_streams,
                 "Server-Sent Event streams open at once at most")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
}

std::string read_token(const std::string& file) {
  if (file.empty()) return {};
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read token file " + file);
  std::stringstream text;
  text << in.rdbuf();
  std::string token = text.str();
  const auto end = token.find_last_not_of(" \t\r\n");
  token.erase(end == std::string::npos ? 0 : end + 1);
  token.erase(0, token.find_first_not_of(" \t\r\n"));
  if (token.empty()) throw std::runtime_error("token file " + file + " is empty");
  return token;
}

}  // namespace grainstorm::server
