#include "grainstorm/analysis/sweep_runner.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <numeric>
#include <thread>

namespace grainstorm::analysis {

namespace {

class StoppableProbe : public RunProbe {
 public:
  StoppableProbe(const Simulation& sim, const std::function<bool()>& stop)
      : RunProbe(sim), stop_(stop) {}
  bool should_stop() override { return stop_ && stop_(); }

 private:
  const std::function<bool()>& stop_;
};

double cost(const RunSpec& r) {
  return static_cast<double>(r.scene.grains.count) * static_cast<double>(r.scene.run.steps);
}

}  // namespace

RunResult run_one(const RunSpec& spec, bool keep_final_state, const std::function<bool()>& stop) {
  Simulation sim(spec.scene);
  StoppableProbe probe(sim, stop);
  const Summary summary = sim.run(probe);
  RunResult r = probe.result(summary);
  r.index = spec.index;
  if (keep_final_state) r.final_state = sim.snapshot();
  return r;
}

std::vector<RunResult> run_sweep(const SweepPlan& plan, const RunnerOptions& options,
                                 const RunDone& done) {
  std::vector<std::size_t> order(plan.runs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return cost(plan.runs[a]) > cost(plan.runs[b]);
  });
  std::vector<RunResult> results(plan.runs.size());
  std::atomic<std::size_t> next{0};
  std::mutex report;
  std::exception_ptr failure;
  auto worker = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < order.size();) {
      if (options.stop && options.stop()) return;
      const RunSpec& spec = plan.runs[order[k]];
      try {
        RunResult r = run_one(spec, options.keep_final_state, options.stop);
        const std::lock_guard lock(report);
        done(spec, r);
        results[order[k]] = std::move(r);
      } catch (...) {
        const std::lock_guard lock(report);
        if (!failure) failure = std::current_exception();
        next.store(order.size());  // the first failure ends the sweep
      }
    }
  };
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(order.size())));
  std::vector<std::thread> threads;
  for (int t = 0; t < jobs; ++t) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

}  // namespace grainstorm::analysis
