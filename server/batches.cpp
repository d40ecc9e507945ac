#include "batches.hpp"

#include <algorithm>
#include <map>
#include <random>
#include <sstream>

#include "grainstorm/analysis/ensemble.hpp"
#include "grainstorm/analysis/sweep_grid_json.hpp"
#include "grainstorm/analysis/sweep_output.hpp"
#include "grainstorm/protocol/rpc.hpp"
#include "grainstorm/protocol/scene_json.hpp"
#include "params.hpp"

namespace grainstorm::server {
namespace {

using nlohmann::json;
namespace an = grainstorm::analysis;

std::string new_batch_id() {
  static thread_local std::mt19937_64 random{std::random_device{}()};
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id = "b-";
  for (std::uint64_t bits = random(); id.size() < 14; bits >>= 4) id += kHex[bits & 15];
  return id;
}

// Before expanding anything: a grid of more runs than the limit is refused unbuilt.
std::int64_t run_count(const an::SweepGrid& g) {
  double n = g.seeds;
  for (const std::size_t axis : {g.layers.size(), g.levitation_charge.size(), g.rules.size(),
                                 g.reentries.size(), g.box.size(), g.sides.size()})
    n *= static_cast<double>(std::max<std::size_t>(axis, 1));
  return static_cast<std::int64_t>(std::min(n, 1e18));
}

// A batch as the store keeps it: its spec (base scene and grid) and its runs in run order.
struct StoredBatch {
  std::string spec;
  std::vector<JobRecord> runs;
  an::SweepPlan plan() const {
    const json doc = json::parse(spec);
    return an::expand(doc.at("scene"), an::grid_from_json(doc.at("grid")));
  }
};

StoredBatch load(const JobManager& jobs, const std::string& id) {
  auto spec = jobs.store().batch(id);
  if (!spec) throw JobError(JobError::Kind::unknown_job, "no batch \"" + id + "\"");
  return {std::move(*spec), jobs.store().batch_jobs(id)};
}

JobRecord run_record(const JobManager& jobs, const std::string& batch, const an::RunSpec& spec,
                     int priority) {
  const json scene = protocol::to_json(jobs.validate(protocol::to_json(spec.scene)));
  JobRecord job;
  job.id = batch + "-" + std::to_string(spec.index);
  job.priority = priority;
  job.name = scene.at("name").get<std::string>();
  job.scene = scene.dump();
  job.submitted_at = unix_now();
  job.steps_total = scene.at("run").at("steps").get<std::int64_t>();
  job.batch = batch;
  job.batch_index = spec.index;
  return job;
}

}  // namespace

json submit_batch(JobManager& jobs, const json& scene, const json& grid, int priority,
                  std::optional<std::string> id) {
  if (id && id->size() > 40) throw protocol::rpc::invalid_params("/id", "at most 40 characters");
  an::SweepGrid parsed;
  try {
    parsed = an::grid_from_json(grid, "/grid");
  } catch (const protocol::ValidationError& e) {
    throw protocol::rpc::invalid_params(e.path(), e.reason());
  }
  const std::int64_t count = run_count(parsed);
  if (count > kMaxBatchRuns) {
    throw protocol::rpc::standard_error(
        protocol::rpc::code::limit_exceeded,
        json{{"path", "/grid"},
             {"reason", std::to_string(count) + " runs exceed the limit of " +
                            std::to_string(kMaxBatchRuns) + " a batch"},
             {"limit", kMaxBatchRuns}});
  }
  const Scene checked = jobs.validate(scene);
  if (checked.output.trajectory) {
    throw JobError::in_scene(JobError::Kind::invalid_scene, "/output/trajectory",
                             "a batch's runs write no trajectory: run one scene with output."
                             "trajectory as a job, or with `grainstorm run`");
  }
  const json base = protocol::to_json(checked);
  an::SweepPlan plan;
  try {
    plan = an::expand(base, parsed);
  } catch (const protocol::ValidationError& e) {
    throw JobError::in_scene(JobError::Kind::invalid_scene, e.path(), e.reason());
  }
  const std::string batch = id.value_or(new_batch_id());
  std::vector<JobRecord> runs;
  for (const an::RunSpec& spec : plan.runs) runs.push_back(run_record(jobs, batch, spec, priority));
  const json spec = {{"scene", base}, {"grid", an::to_json(parsed)}};
  const bool created = jobs.submit_batch(batch, spec.dump(), std::move(runs));
  json out = batch_status(jobs, batch);
  out["created"] = created;
  return out;
}

json batch_status(const JobManager& jobs, const std::string& id) {
  const std::vector<JobRecord> runs = load(jobs, id).runs;
  std::map<std::string, std::int64_t> states;
  for (const JobState s : {JobState::queued, JobState::running, JobState::succeeded,
                           JobState::failed, JobState::cancelled})
    states[std::string(to_string(s))] = 0;
  std::int64_t done = 0, total = 0;
  bool finished = true;
  for (const JobRecord& run : runs) {
    ++states[std::string(to_string(run.state))];
    finished = finished && is_terminal(run.state);
    // A finished run counts whole: one that ended early (cancelled, failed) has no more to do.
    done += is_terminal(run.state) ? run.steps_total : run.steps_done;
    total += run.steps_total;
  }
  return {
      {"id", id},
      {"runs", runs.size()},
      {"states", states},
      {"progress",
       {{"steps", done},
        {"steps_total", total},
        {"fraction", total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 0.0}}},
      {"finished", finished}};
}

json batch_result(const JobManager& jobs, const std::string& id) {
  const StoredBatch batch = load(jobs, id);
  const std::vector<JobRecord>& runs = batch.runs;
  for (const JobRecord& run : runs) {
    if (!is_terminal(run.state)) {
      throw JobError::not_finished(run.state, "batch " + id + " has runs " +
                                                  std::string(to_string(run.state)) +
                                                  " (batch.status counts them)");
    }
  }
  const an::SweepPlan plan = batch.plan();
  std::vector<an::RunResult> results(plan.runs.size());
  json failed = json::array();
  std::ostringstream runs_csv;
  an::write_runs_csv_header(runs_csv);
  std::int64_t succeeded = 0;
  for (const JobRecord& run : runs) {
    const auto index = static_cast<std::size_t>(run.batch_index);
    if (run.state != JobState::succeeded) {
      failed.push_back({{"index", index},
                        {"id", run.id},
                        {"state", to_string(run.state)},
                        {"error", run.error}});
      continue;
    }
    results[index] = an::run_from_json(json::parse(run.summary).at("sweep_run"));
    an::write_runs_csv_row(runs_csv, plan.runs[index], results[index]);
    ++succeeded;
  }
  const auto points = an::aggregate(plan, results);
  std::ostringstream points_csv;
  an::write_points_csv(points_csv, points);
  return {{"id", id},
          {"runs", runs.size()},
          {"succeeded", succeeded},
          {"failed", failed},
          {"points", an::points_json(points)},
          {"fits", an::fits_json(an::fit_depth_groups(points))},
          {"points_csv", points_csv.str()},
          {"runs_csv", runs_csv.str()}};
}

json batch_runs(const JobManager& jobs, const std::string& id, std::int64_t from,
                std::int64_t limit) {
  const StoredBatch batch = load(jobs, id);
  const an::SweepPlan plan = batch.plan();
  json out = json::array();
  std::optional<std::int64_t> next;
  for (const JobRecord& run : batch.runs) {
    if (run.batch_index < from || run.state != JobState::succeeded) continue;
    if (static_cast<std::int64_t>(out.size()) == limit) {
      next = run.batch_index;
      break;
    }
    const auto index = static_cast<std::size_t>(run.batch_index);
    out.push_back(an::run_json(plan.runs[index],
                               an::run_from_json(json::parse(run.summary).at("sweep_run"))));
  }
  return {{"runs", out}, {"next", next ? json(*next) : json(nullptr)}};
}

json cancel_batch(JobManager& jobs, const std::string& id) {
  for (const JobRecord& run : load(jobs, id).runs) {
    if (!is_terminal(run.state)) jobs.cancel(run.id);
  }
  return batch_status(jobs, id);
}

}  // namespace grainstorm::server
