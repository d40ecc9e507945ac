#include "metrics.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>

namespace grainstorm::server {
namespace {

// From half a millisecond (a status read) to ten seconds (a submit waiting for a busy store).
std::vector<double> request_bounds() {
  return {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10};
}

// From 50 us (a WAL append) to a second (a store that makes the job wait).
std::vector<double> write_bounds() {
  return {0.00005, 0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.1, 1};
}

// From a tenth of a second (the tests' tiny scenes) to a day (a deep bed to its plateau).
std::vector<double> job_bounds() {
  return {0.1, 0.5, 1, 5, 10, 30, 60, 300, 900, 3600, 14400, 86400};
}

std::string number(double value) {
  return fmt::format("{}", value);
}

void sample(std::string& out, std::string_view name, std::string_view labels, double value) {
  out += name;
  if (!labels.empty()) {
    out += '{';
    out += labels;
    out += '}';
  }
  out += ' ';
  out += number(value);
  out += '\n';
}

void header(std::string& out, std::string_view name, std::string_view type, std::string_view help) {
  out += fmt::format("# HELP {} {}\n# TYPE {} {}\n", name, help, name, type);
}

}  // namespace

Histogram::Histogram(std::vector<double> bounds)
    : bounds_(std::move(bounds)), counts_(bounds_.size() + 1, 0) {}

void Histogram::observe(double value) {
  const auto bucket = std::lower_bound(bounds_.begin(), bounds_.end(), value) - bounds_.begin();
  ++counts_[static_cast<std::size_t>(bucket)];
  sum_ += value;
  ++count_;
}

void Histogram::write(std::string& out, std::string_view name, std::string_view labels) const {
  const std::string prefix = labels.empty() ? std::string() : std::string(labels) + ",";
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    cumulative += counts_[i];
    const std::string le = i < bounds_.size() ? number(bounds_[i]) : "+Inf";
    sample(out, std::string(name) + "_bucket", prefix + "le=\"" + le + "\"",
           static_cast<double>(cumulative));
  }
  sample(out, std::string(name) + "_sum", labels, sum_);
  sample(out, std::string(name) + "_count", labels, static_cast<double>(count_));
}

Metrics::Metrics() : job_wall_(job_bounds()), frame_writes_(write_bounds()) {}

void Metrics::frame_stored(double seconds) {
  ++frames_stored_;
  std::lock_guard lock(mutex_);
  frame_writes_.observe(seconds);
}

void Metrics::set_workers(unsigned workers) {
  std::lock_guard lock(mutex_);
  worker_rates_.assign(workers, 0.0);
}

void Metrics::particle_steps(unsigned worker, std::int64_t steps, double seconds) {
  particle_steps_ += static_cast<std::uint64_t>(std::max<std::int64_t>(steps, 0));
  std::lock_guard lock(mutex_);
  if (worker < worker_rates_.size() && seconds > 0) {
    worker_rates_[worker] = static_cast<double>(steps) / seconds;
  }
}

void Metrics::worker_idle(unsigned worker) {
  std::lock_guard lock(mutex_);
  if (worker < worker_rates_.size()) worker_rates_[worker] = 0.0;
}

void Metrics::job_ended(double wall_seconds) {
  std::lock_guard lock(mutex_);
  job_wall_.observe(wall_seconds);
}

void Metrics::request(std::string_view port, std::string_view method, double seconds) {
  std::lock_guard lock(mutex_);
  std::pair<std::string, std::string> key{port, method};
  auto it = requests_.find(key);
  if (it == requests_.end()) {
    it = requests_.try_emplace(std::move(key), 0, Histogram(request_bounds())).first;
  }
  ++it->second.first;
  it->second.second.observe(seconds);
}

void Metrics::http_response(int status) {
  std::lock_guard lock(mutex_);
  ++http_responses_[status];
}

void write_family(std::string& out, std::string_view name, std::string_view type,
                  std::string_view help,
                  const std::vector<std::pair<std::string, double>>& samples) {
  header(out, name, type, help);
  for (const auto& [labels, value] : samples) sample(out, name, labels, value);
}

void Metrics::write(std::string& out) const {
  const auto counter = [&out](std::string_view name, std::string_view help, std::uint64_t value) {
    write_family(out, name, "counter", help, {{"", static_cast<double>(value)}});
  };
  counter("grainstorm_particle_steps_total", "Grain-steps computed by this daemon's workers",
          particle_steps_);
  counter("grainstorm_frames_stored_total", "Frames written to the store", frames_stored_);
  counter("grainstorm_frames_streamed_total", "Frames queued to watchers (RPC and SSE)",
          frames_streamed_);
  counter("grainstorm_frames_dropped_total",
          "Live frames not sent to a watcher whose buffer was full", frames_dropped_);
  counter("grainstorm_stream_gaps_total", "job.gap announcements sent", gaps_);

  std::lock_guard lock(mutex_);
  std::vector<std::pair<std::string, double>> rates;
  for (std::size_t w = 0; w < worker_rates_.size(); ++w) {
    rates.emplace_back(fmt::format("worker=\"{}\"", w), worker_rates_[w]);
  }
  write_family(out, "grainstorm_worker_particle_steps_per_second", "gauge",
               "Each worker's rate over its running job's last frame interval (0 when idle)",
               rates);

  header(out, "grainstorm_frame_write_seconds", "histogram",
         "Time a worker waited for a frame to commit to the store");
  frame_writes_.write(out, "grainstorm_frame_write_seconds", "");

  header(out, "grainstorm_job_wall_seconds", "histogram",
         "Wall time of the runs this daemon ended (from its start or resumption)");
  job_wall_.write(out, "grainstorm_job_wall_seconds", "");

  std::vector<std::pair<std::string, double>> counts;
  for (const auto& [key, entry] : requests_) {
    counts.emplace_back(fmt::format("port=\"{}\",method=\"{}\"", key.first, key.second),
                        static_cast<double>(entry.first));
  }
  write_family(out, "grainstorm_requests_total", "counter",
               "Requests answered, by port and method (RPC) or route (HTTP)", counts);
  header(out, "grainstorm_request_duration_seconds", "histogram",
         "Time from a request's parse to its answer, by port and method or route");
  for (const auto& [key, entry] : requests_) {
    entry.second.write(out, "grainstorm_request_duration_seconds",
                       fmt::format("port=\"{}\",method=\"{}\"", key.first, key.second));
  }

  std::vector<std::pair<std::string, double>> responses;
  for (const auto& [status, count] : http_responses_) {
    responses.emplace_back(fmt::format("code=\"{}\"", status), static_cast<double>(count));
  }
  write_family(out, "grainstorm_http_responses_total", "counter", "HTTP responses by status code",
               responses);
}

}  // namespace grainstorm::server
