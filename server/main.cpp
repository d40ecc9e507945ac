// grainstormd: the JSON-RPC job server. Wires the store, queue, workers and listener together and
// runs until SIGTERM or SIGINT.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/thread_pool.hpp>
#include <csignal>
#include <filesystem>
#include <future>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include "dispatcher.hpp"
#include "fleet.hpp"
#include "frame_hub.hpp"
#include "http_listener.hpp"
#include "http_routes.hpp"
#include "job_manager.hpp"
#include "job_queue.hpp"
#include "listener.hpp"
#include "methods.hpp"
#include "options.hpp"
#include "postgres_store.hpp"
#include "sqlite_store.hpp"

namespace {

namespace asio = boost::asio;
namespace gs = grainstorm::server;

void setup_logging(const std::string& level) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("grainstormd"));
  spdlog::set_level(spdlog::level::from_str(level));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
}

std::vector<std::thread> start_threads(unsigned count, const std::function<void()>& body) {
  std::vector<std::thread> threads;
  for (unsigned i = 0; i < count; ++i) threads.emplace_back(body);
  return threads;
}

void join(std::vector<std::thread>& threads) {
  for (auto& t : threads) t.join();
}

// This daemon's name on the jobs it claims in a fleet: --name, or its host and --data directory.
std::string fleet_name(const gs::Options& options) {
  if (!options.name.empty()) return options.name;
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  return std::string(host) + ":" +
         std::filesystem::absolute(options.data).lexically_normal().string();
}

std::unique_ptr<gs::JobStore> open_store(const gs::Options& options) {
  if (!options.store_url.empty()) {
    return std::make_unique<gs::PostgresStore>(options.store_url, fleet_name(options),
                                               options.lease_seconds);
  }
  std::filesystem::create_directories(options.data);
  return std::make_unique<gs::SqliteStore>(options.data, options.store);
}

// A heartbeat several times a lease, and at least every second: a cancel a NOTIFY missed is seen
// within one.
std::chrono::milliseconds heartbeat(double lease_seconds) {
  return std::chrono::milliseconds(
      static_cast<long>(std::min(1000.0, lease_seconds * 1000.0 / 3.0)));
}

std::shared_ptr<gs::HttpListener> start_http(asio::io_context& io, gs::Options& options,
                                             const gs::HttpRoutes& routes, gs::JobManager& jobs,
                                             asio::thread_pool& pool) {
  options.http.request_timeout = options.session.request_timeout;
  options.http.write_timeout = options.session.write_timeout;
  options.http.stream_buffer_bytes = options.session.stream_buffer_bytes;
  const asio::ip::tcp::endpoint endpoint(asio::ip::make_address(options.listen),
                                         static_cast<unsigned short>(options.http_port));
  auto http = std::make_shared<gs::HttpListener>(
      io, endpoint, gs::HttpSession::Port{routes, jobs, pool, options.http, nullptr, nullptr});
  http->start();
  return http;
}

int serve(gs::Options& options) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  if (options.workers == 0) options.workers = cores;
  if (options.jobs.max_threads == 0) options.jobs.max_threads = cores;
  const std::unique_ptr<gs::JobStore> store = open_store(options);
  if (options.store_url.empty())
    options.policy.trajectories = std::filesystem::path(options.data) / "trajectories";
  gs::FrameHub hub;
  gs::JobQueue queue(options.queue_capacity);
  std::optional<gs::Fleet> fleet;
  if (auto* shared = dynamic_cast<gs::PostgresStore*>(store.get())) {
    fleet.emplace(*shared, hub,
                  gs::FleetOptions{options.policy.max_crashes, heartbeat(options.lease_seconds)});
    spdlog::info("a fleet store (PostgreSQL): claims as {}, lease {} s", shared->owner(),
                 options.lease_seconds);
  }
  gs::JobManager jobs(*store, hub, queue, options.jobs, options.policy, fleet ? &*fleet : nullptr);
  jobs.recover();
  if (fleet) fleet->start(jobs.fleet_local());
  // The tender calls into `jobs`: it stops before `jobs` goes, however serve() leaves.
  const std::unique_ptr<gs::Fleet, void (*)(gs::Fleet*)> tender(fleet ? &*fleet : nullptr,
                                                                [](gs::Fleet* f) { f->stop(); });

  asio::io_context io;
  const asio::ip::tcp::endpoint endpoint(asio::ip::make_address(options.listen), options.port);
  const std::string token = gs::read_token(options.token_file);
  if (!endpoint.address().is_loopback() && token.empty()) {
    spdlog::warn(
        "listening on {} without --token-file: anyone who can reach this port may submit, cancel "
        "and delete jobs; there is no TLS either (docs/server.md, Security)",
        options.listen);
  }
  jobs.metrics().set_workers(options.workers);
  gs::Dispatcher dispatcher(options.dispatch, &jobs.metrics());
  std::shared_ptr<gs::Listener> listener;
  const gs::MethodContext context{jobs,
                                  options,
                                  token,
                                  [&listener] { return listener ? listener->connections() : 0; },
                                  [&listener] { return listener ? listener->queued_bytes() : 0; },
                                  gs::unix_now()};
  gs::add_methods(dispatcher, context);
  asio::thread_pool request_pool(options.request_threads);
  asio::thread_pool bulk_lane(1);
  asio::thread_pool write_lane(1);  // writes wait for the store one at a time anyway
  const gs::Session::Pools pools{request_pool, bulk_lane, write_lane};
  if (!options.no_listen) {
    listener = std::make_shared<gs::Listener>(io, pools, endpoint, dispatcher, jobs,
                                              options.session, options.max_connections);
    listener->start();
  }
  std::shared_ptr<gs::HttpListener> http;
  const gs::HttpRoutes routes(
      dispatcher, context,
      {[&http] { return http->connections(); }, [&http] { return http->event_streams(); }});
  if (options.http_port >= 0) {
    http = start_http(io, options, routes, jobs, request_pool);
  }

  std::promise<int> stop_signal;
  asio::signal_set signals(io, SIGTERM, SIGINT);
  signals.async_wait([&](const boost::system::error_code& ec, int signal) {
    if (!ec) stop_signal.set_value(signal);
  });

  auto workers = start_threads(options.workers, [&jobs] { jobs.work(); });
  auto io_threads = start_threads(options.io_threads, [&io] { io.run(); });
  if (listener) {
    spdlog::info("listening on {}:{} with {} worker(s), store {}", options.listen, listener->port(),
                 options.workers, options.store_url.empty() ? options.data : "PostgreSQL");
    // Tests and scripts that ask for --port 0 read the chosen port from this line.
    std::cout << "grainstormd listening on " << options.listen << ":" << listener->port()
              << std::endl;
  } else {
    spdlog::info("working with {} worker(s), no port open (--no-listen)", options.workers);
    std::cout << "grainstormd working, not listening" << std::endl;
  }
  if (http) {
    spdlog::info("HTTP (read-only) on {}:{}", options.listen, http->port());
    std::cout << "grainstormd http on " << options.listen << ":" << http->port() << std::endl;
  }

  const int signal = stop_signal.get_future().get();
  spdlog::info(
      "signal {}: stopping; running jobs stop at their next step, checkpointed, and are re-queued",
      signal);
  if (listener) listener->stop();
  if (http) http->stop();
  jobs.stop();
  join(workers);
  if (fleet) fleet->stop();
  io.stop();
  join(io_threads);
  request_pool.join();
  bulk_lane.join();
  write_lane.join();
  spdlog::info("stopped");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"grainstormd: the grainstorm JSON-RPC job server (see docs/server.md)"};
  gs::Options options;
  gs::add_options(app, options);
  app.set_version_flag("--version", GRAINSTORM_VERSION);
  CLI11_PARSE(app, argc, argv);
  setup_logging(options.log_level);
  try {
    return serve(options);
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}
