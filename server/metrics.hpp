// The daemon's own measurements, counted where they happen (jobs, watches, both ports) and written
// for GET /metrics in Prometheus' text exposition format 0.0.4 (docs/server.md, Metrics).
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace grainstorm::server {

// Cumulative buckets of observations, as Prometheus' histogram type wants them.
class Histogram {
 public:
  explicit Histogram(std::vector<double> bounds);
  void observe(double value);
  // name_bucket{labels,le=...}, name_sum{labels}, name_count{labels}; `labels` without braces.
  void write(std::string& out, std::string_view name, std::string_view labels) const;

 private:
  std::vector<double> bounds_;
  std::vector<std::uint64_t> counts_;  // per bucket, not cumulative; the last is +Inf
  double sum_ = 0.0;
  std::uint64_t count_ = 0;
};

class Metrics {
 public:
  Metrics();
  void set_workers(unsigned workers);

  // A frame committed to the store in `seconds` (by the worker, which waits for it).
  void frame_stored(double seconds);
  void frame_streamed() { ++frames_streamed_; }
  void frame_dropped() { ++frames_dropped_; }
  void gap() { ++gaps_; }
  // `steps` particle-steps computed by `worker` in `seconds`: the counter, and the worker's rate.
  void particle_steps(unsigned worker, std::int64_t steps, double seconds);
  void worker_idle(unsigned worker);
  void job_ended(double wall_seconds);
  // A request answered on `port` ("rpc" or "http"): `method` is a method name or a route, from a
  // fixed set, so that clients cannot make up series.
  void request(std::string_view port, std::string_view method, double seconds);
  void http_response(int status);

  // The counters and histograms; the values of the moment (jobs by state, connections) are the
  // caller's, written with gauge().
  void write(std::string& out) const;

 private:
  std::atomic<std::uint64_t> frames_stored_{0};
  std::atomic<std::uint64_t> frames_streamed_{0};
  std::atomic<std::uint64_t> frames_dropped_{0};
  std::atomic<std::uint64_t> gaps_{0};
  std::atomic<std::uint64_t> particle_steps_{0};

  mutable std::mutex mutex_;  // what follows
  std::vector<double> worker_rates_;
  Histogram job_wall_;
  Histogram frame_writes_;
  std::map<std::pair<std::string, std::string>, std::pair<std::uint64_t, Histogram>> requests_;
  std::map<int, std::uint64_t> http_responses_;
};

// One metric family's HELP and TYPE lines, then one sample per entry of `samples` (labels without
// braces, or empty, and the value).
void write_family(std::string& out, std::string_view name, std::string_view type,
                  std::string_view help,
                  const std::vector<std::pair<std::string, double>>& samples);

}  // namespace grainstorm::server
