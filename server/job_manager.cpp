#include "job_manager.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <random>
#include <utility>

#include "grainstorm/analysis/trajectory.hpp"
#include "grainstorm/protocol/checkpoint_interval.hpp"
#include "grainstorm/protocol/frame_json.hpp"
#include "grainstorm/protocol/scene_json.hpp"
#include "job_error.hpp"
#include "job_runner.hpp"
#include "notifications.hpp"

namespace grainstorm::server {
namespace {

using nlohmann::json;

Scene parse_scene_param(const json& doc) {
  try {
    return protocol::parse_scene(doc);
  } catch (const protocol::ValidationError& e) {
    throw JobError::in_scene(JobError::Kind::invalid_scene, e.path(), e.reason());
  }
}

void check_limit(std::int64_t value, std::int64_t limit, const char* path, const char* what) {
  if (value <= limit) return;
  throw JobError::in_scene(JobError::Kind::limit_exceeded, path,
                           std::to_string(value) + " " + what + " exceed this server's limit of " +
                               std::to_string(limit),
                           limit);
}

JobError store_unwritable(const StoreUnwritable& e, const std::string& what) {
  return JobError(JobError::Kind::store_unwritable, "the job store takes no writes now (" +
                                                        std::string(e.what()) + "); " + what +
                                                        "; try again later");
}

}  // namespace

// Stores and fans out the frames of one run; frames are encoded once for all watchers.
class JobManager::Hooks final : public RunHooks {
 public:
  Hooks(JobManager& manager, std::string id, Running& running, std::int64_t from_step)
      : manager_(manager),
        id_(std::move(id)),
        running_(running),
        interval_(protocol::CheckpointInterval::parse(manager.policy_.checkpoint_every)),
        last_step_(from_step),
        last_time_(std::chrono::steady_clock::now()) {}

  // A frame is streamed only once it is stored. One that cannot be stored before the job is
  // cancelled or the daemon stops is dropped: the run stops at its next step anyway.
  void on_frame(std::int64_t seq, std::int64_t step, std::int64_t grains,
                std::string frame_json) override {
    const auto store = [&] { manager_.store_.add_frame(id_, seq, step, frame_json); };
    const auto began = std::chrono::steady_clock::now();
    if (!persist(store)) return;
    manager_.metrics_.frame_stored(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count());
    manager_.hub_.publish_frame(id_, seq, frame_line(id_, frame_json));
    count_steps(step, grains);
  }
  bool should_stop() override { return running_.cancel || running_.lost || manager_.stopping_; }

  bool checkpoint_due(std::int64_t step) override { return interval_.due(step); }
  // Stored after the frames it counts (each committed before it was streamed), so that the
  // store never holds a checkpoint ahead of its frames.
  void on_checkpoint(JobCheckpoint c) override {
    persist([&] { manager_.store_.save_checkpoint(id_, c.step, c.frames, c.body); });
  }

 private:
  // A write the fleet's store refuses because the job is another daemon's now stops the run.
  bool persist(const std::function<void()>& write) {
    try {
      return manager_.persist(id_, JobState::running, write, [this] { return should_stop(); });
    } catch (const LeaseLost& e) {
      spdlog::warn("{}; it stops here", e.what());
      running_.lost = true;
      return false;
    }
  }

  // The particle-steps since the last frame, and their rate, for /metrics.
  void count_steps(std::int64_t step, std::int64_t grains) {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - last_time_).count();
    manager_.metrics_.particle_steps(running_.worker, (step - last_step_) * grains, seconds);
    last_step_ = step;
    last_time_ = now;
  }

  JobManager& manager_;
  std::string id_;
  Running& running_;
  protocol::CheckpointInterval interval_;
  std::int64_t last_step_;
  std::chrono::steady_clock::time_point last_time_;
};

JobManager::JobManager(JobStore& store, FrameHub& hub, JobQueue& queue, JobLimits limits,
                       JobPolicy policy, Fleet* fleet)
    : store_(store), hub_(hub), queue_(queue), limits_(limits), policy_(policy), fleet_(fleet) {}

// A store that cannot record the recovery still comes up: its jobs are queued from what it says,
// and the first write that finds room records them as they go.
void JobManager::recover() {
  try {
    for (const std::string& id : store_.recover(policy_.max_crashes, unix_now())) {
      spdlog::error("job {} failed: the daemon died {} time(s) while running it", id,
                    policy_.max_crashes);
    }
  } catch (const StoreUnwritable& e) {
    spdlog::error("cannot record the recovery ({}); queuing the unfinished jobs anyway", e.what());
  }
  if (fleet_) {
    apply_retention();
    return;
  }
  const auto jobs = store_.unfinished();
  for (const JobRecord& job : jobs) queue_.restore({job.id, job.priority, job.order});
  if (!jobs.empty()) spdlog::info("recovered {} queued job(s) from the store", jobs.size());
  apply_retention();
}

Scene JobManager::validate(const json& scene) const {
  Scene parsed = parse_scene_param(scene);
  if (parsed.output.trajectory && policy_.trajectories.empty()) {
    throw JobError::in_scene(JobError::Kind::invalid_scene, "/output/trajectory",
                             "a fleet's jobs move between daemons, so they write no trajectory: "
                             "run the scene with `grainstorm run SCENE --out DIR`");
  }
  check_limit(parsed.grains.count, limits_.max_grains, "/grains/count", "grains");
  check_limit(parsed.run.steps, limits_.max_steps, "/run/steps", "steps");
  check_limit(parsed.run.threads, limits_.max_threads, "/run/threads", "threads");
  const std::int64_t frame_bytes = protocol::frame_bytes_bound(parsed);
  check_limit(frame_bytes, limits_.max_frame_bytes, "/output",
              "bytes per frame (histogram_bins and profile slices)");
  // In double: flags may raise both factors far enough to overflow an int64.
  const double job_bytes =
      static_cast<double>(frame_bytes) * static_cast<double>(protocol::frame_count_bound(parsed));
  check_limit(static_cast<std::int64_t>(std::min(job_bytes, 9e18)), limits_.max_job_bytes,
              "/output/every", "bytes of frames in all (steps / every frames)");
  return parsed;
}

JobManager::Submission JobManager::submit(const json& scene, int priority,
                                          std::optional<std::string> id) {
  if (stopping_) throw JobError(JobError::Kind::shutting_down, "server is shutting down");
  JobRecord job = make_record(protocol::to_json(validate(scene)), priority, id.value_or(""));

  std::lock_guard lock(submit_mutex_);
  if (id) {
    if (auto existing = store_.find(*id)) {
      if (existing->scene == job.scene) return {std::move(*existing), false};
      throw JobError(JobError::Kind::id_conflict, "a job with this id has another scene");
    }
  } else {
    job.id = new_id();
  }
  check_room();
  try {
    job.order = store_.insert(job);
  } catch (const StoreUnwritable& e) {
    throw store_unwritable(e, "nothing was queued");
  }
  if (fleet_) {
    fleet_->wake();
  } else {
    queue_.push({job.id, job.priority, job.order});
  }
  spdlog::info("job {} queued ({}, priority {})", job.id, job.name, job.priority);
  return {std::move(job), true};
}

// Only submissions and extensions push, and they hold submit_mutex_, so the room found here is
// still there; in a fleet other daemons may push too, so the limit holds within a few jobs.
void JobManager::check_room() const {
  if (queued() >= queue_.capacity()) {
    throw JobError(JobError::Kind::queue_full,
                   "the queue holds its limit of " + std::to_string(queue_.capacity()) + " jobs");
  }
}

std::size_t JobManager::queued() const {
  return fleet_ ? static_cast<std::size_t>(store_.count(JobState::queued)) : queue_.size();
}

bool JobManager::submit_batch(const std::string& id, const std::string& spec,
                              std::vector<JobRecord> runs) {
  if (stopping_) throw JobError(JobError::Kind::shutting_down, "server is shutting down");
  std::lock_guard lock(submit_mutex_);
  if (const auto existing = store_.batch(id)) {
    if (*existing == spec) return false;
    throw JobError(JobError::Kind::id_conflict, "a batch with this id has another scene or grid");
  }
  if (queued() + runs.size() > queue_.capacity()) {
    throw JobError(JobError::Kind::queue_full,
                   "the batch's " + std::to_string(runs.size()) + " runs do not fit the queue's " +
                       std::to_string(queue_.capacity() - std::min(queued(), queue_.capacity())) +
                       " free places");
  }
  std::vector<std::int64_t> orders;
  try {
    orders = store_.insert_batch(id, spec, unix_now(), runs);
  } catch (const StoreUnwritable& e) {
    throw store_unwritable(e, "nothing was queued");
  }
  if (fleet_) {
    fleet_->wake();
  } else {
    for (std::size_t i = 0; i < runs.size(); ++i)
      queue_.push({runs[i].id, runs[i].priority, orders[i]});
  }
  spdlog::info("batch {} queued: {} runs", id, runs.size());
  return true;
}

JobRecord JobManager::make_record(const json& scene, int priority, std::string id) const {
  JobRecord job;
  job.id = std::move(id);
  job.priority = priority;
  job.name = scene.at("name").get<std::string>();
  job.scene = scene.dump();
  job.submitted_at = unix_now();
  job.steps_total = scene.at("run").at("steps").get<std::int64_t>();
  return job;
}

// Random ids, so ids of a wiped and restarted daemon do not collide with ones clients remember.
std::string JobManager::new_id() {
  static thread_local std::mt19937_64 random{std::random_device{}()};
  static constexpr char kHex[] = "0123456789abcdef";
  for (;;) {
    std::string id = "j-";
    for (std::uint64_t bits = random(); id.size() < 14; bits >>= 4) id += kHex[bits & 15];
    if (!store_.find(id)) return id;
  }
}

namespace {

JobRecord known(std::optional<JobRecord> job, std::string_view id) {
  if (!job) {
    throw JobError(JobError::Kind::unknown_job, "no job \"" + std::string(id) + "\"");
  }
  return std::move(*job);
}

}  // namespace

JobRecord JobManager::get(std::string_view id) const {
  return known(store_.status(id), id);
}

JobRecord JobManager::get_with_texts(std::string_view id) const {
  return known(store_.find(id), id);
}

JobRecord JobManager::result(std::string_view id) const {
  JobRecord job = get_with_texts(id);
  if (!is_terminal(job.state)) {
    throw JobError::not_finished(job.state, "job is " + std::string(to_string(job.state)));
  }
  return job;
}

JobManager::Cancellation JobManager::cancel(std::string_view id) {
  const JobRecord job = get(id);
  if (is_terminal(job.state)) return {job, false};
  if (fleet_) return cancel_in_fleet(job);
  // Out of the queue before the store says cancelled, so that no worker starts it meanwhile; back
  // in its place if the store cannot say so, so that it still runs.
  if (const auto queued = queue_.take(id)) {
    try {
      log_pruned(
          store_.finish(job.id, JobState::cancelled, unix_now(), "", "", policy_.keep_finished));
    } catch (const StoreUnwritable& e) {
      queue_.restore(*queued);
      throw store_unwritable(e, "the job was not cancelled and stays queued");
    } catch (...) {
      queue_.restore(*queued);
      throw;
    }
    hub_.publish_state(job.id, JobState::cancelled, state_line(job.id, JobState::cancelled, ""));
    spdlog::info("job {} cancelled while queued", job.id);
  } else {
    std::lock_guard lock(running_mutex_);
    if (const auto it = running_.find(id); it != running_.end()) it->second->cancel = true;
  }
  return {get(id), true};
}

// The store cancels a queued job, or asks the daemon running it to stop (its tender hears it).
JobManager::Cancellation JobManager::cancel_in_fleet(const JobRecord& job) {
  PostgresStore::CancelOutcome outcome{};
  try {
    outcome = fleet_->store().cancel(job.id, unix_now(), policy_.keep_finished);
  } catch (const StoreUnwritable& e) {
    throw store_unwritable(e, "the job was not cancelled");
  }
  if (outcome == PostgresStore::CancelOutcome::cancelled) {
    hub_.publish_state(job.id, JobState::cancelled, state_line(job.id, JobState::cancelled, ""));
    spdlog::info("job {} cancelled while queued", job.id);
  } else if (outcome == PostgresStore::CancelOutcome::requested) {
    std::lock_guard lock(running_mutex_);
    if (const auto it = running_.find(job.id); it != running_.end()) it->second->cancel = true;
  }
  return {get(job.id), outcome != PostgresStore::CancelOutcome::finished};
}

void JobManager::remove(std::string_view id) {
  const JobRecord job = get(id);
  if (!is_terminal(job.state)) {
    throw JobError::not_finished(
        job.state, "job is " + std::string(to_string(job.state)) + ": cancel it first");
  }
  try {
    if (!store_.remove(id)) get(id);  // deleted meanwhile: unknown now
  } catch (const StoreUnwritable& e) {
    throw store_unwritable(e, "the job was not deleted");
  }
  remove_trajectory(job.id);
  spdlog::info("job {} deleted", job.id);
}

// A directory per job, "job-ID": an id such as ".." names no other directory.
std::filesystem::path JobManager::trajectory_dir(std::string_view id) const {
  if (policy_.trajectories.empty()) return {};
  return policy_.trajectories / ("job-" + std::string(id));
}

void JobManager::remove_trajectory(std::string_view id) const {
  std::error_code ec;
  if (!policy_.trajectories.empty()) std::filesystem::remove_all(trajectory_dir(id), ec);
  if (ec) spdlog::warn("job {}: cannot remove its trajectory: {}", id, ec.message());
}

// After the retention deleted jobs: the trajectories of jobs the store no longer holds go too.
void JobManager::prune_trajectories() const {
  std::error_code ec;
  if (policy_.trajectories.empty() || !std::filesystem::is_directory(policy_.trajectories, ec)) {
    return;
  }
  for (const auto& entry : std::filesystem::directory_iterator(policy_.trajectories, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("job-") && !store_.status(name.substr(4)))
      remove_trajectory(name.substr(4));
  }
}

std::optional<JobManager::TrajectoryChunk> JobManager::trajectory(std::string_view id,
                                                                  std::uint64_t offset,
                                                                  std::size_t limit) const {
  get(id);
  const std::filesystem::path dir = trajectory_dir(id);
  if (dir.empty()) return std::nullopt;
  for (const auto format : {TrajectoryFormat::gsd, TrajectoryFormat::lammps}) {
    const std::string file = analysis::trajectory_file_name(format);
    std::ifstream in(dir / file, std::ios::binary);
    if (!in) continue;
    in.seekg(0, std::ios::end);
    TrajectoryChunk chunk{file, static_cast<std::uint64_t>(in.tellg()), {}};
    if (offset < chunk.size) {
      chunk.bytes.resize(
          static_cast<std::size_t>(std::min<std::uint64_t>(limit, chunk.size - offset)));
      in.seekg(static_cast<std::streamoff>(offset));
      in.read(chunk.bytes.data(), static_cast<std::streamsize>(chunk.bytes.size()));
      chunk.bytes.resize(static_cast<std::size_t>(in.gcount()));
    }
    return chunk;
  }
  return std::nullopt;
}

JobRecord JobManager::extend(std::string_view id, std::int64_t steps) {
  if (stopping_) throw JobError(JobError::Kind::shutting_down, "server is shutting down");
  const JobRecord job = get_with_texts(id);
  if (!is_terminal(job.state)) {
    throw JobError::not_finished(job.state, "job is " + std::string(to_string(job.state)) +
                                                ": only a finished job can be extended");
  }
  const auto refuse = [](const std::string& why) {
    throw JobError(JobError::Kind::not_extendable, why);
  };
  if (job.state != JobState::succeeded)
    refuse("job " + std::string(to_string(job.state)) + "; only a succeeded job can be extended");
  const json summary = json::parse(job.summary, nullptr, false);
  if (summary.contains("plateau") && summary["plateau"].value("reached", false))
    refuse("the run ended on its plateau (run.until.plateau); a longer run would end there too");
  json scene = json::parse(job.scene);
  const std::int64_t old_steps = scene["run"]["steps"].get<std::int64_t>();
  if (steps > limits_.max_steps - old_steps)
    throw JobError::in_scene(JobError::Kind::limit_exceeded, "/run/steps",
                             std::to_string(old_steps) + " + " + std::to_string(steps) +
                                 " steps exceed this server's limit of " +
                                 std::to_string(limits_.max_steps),
                             limits_.max_steps);
  scene["run"]["steps"] = old_steps + steps;
  const std::string longer = protocol::to_json(validate(scene)).dump();

  std::lock_guard lock(submit_mutex_);
  check_room();
  bool extended = false;
  try {
    extended = store_.extend(job.id, longer, old_steps + steps);
  } catch (const StoreUnwritable& e) {
    throw store_unwritable(e, "the job was not extended");
  }
  if (!extended)
    refuse(
        "the job is no longer a succeeded job with a checkpoint to go on from (extended or "
        "deleted meanwhile, or it finished before checkpoints were kept)");
  if (fleet_) {
    fleet_->wake();
  } else {
    queue_.push({job.id, job.priority, job.order});
  }
  hub_.publish_state(job.id, JobState::queued, state_line(job.id, JobState::queued, ""));
  spdlog::info("job {} extended by {} steps to {}, queued", job.id, steps, old_steps + steps);
  return get(id);
}

std::optional<std::string> JobManager::paused(std::string_view id) const {
  std::lock_guard lock(running_mutex_);
  const auto it = running_.find(id);
  return it == running_.end() ? std::nullopt : it->second->paused;
}

SharedLine JobManager::pause_notice(std::string_view id) const {
  std::lock_guard lock(running_mutex_);
  const auto it = running_.find(id);
  return it == running_.end() ? nullptr : it->second->pause_notice;
}

void JobManager::work() {
  const unsigned worker = workers_++;
  if (fleet_) {
    work_claims(worker);
    return;
  }
  std::shared_ptr<Running> running;
  while (auto job = queue_.pop([&](const QueuedJob& j) { running = claim(j, worker); })) {
    run_guarded(job->id, [&] { run(*job, *running); });
    metrics_.worker_idle(worker);
  }
}

// In a fleet the store's claim starts the job, so the run goes on from there.
void JobManager::work_claims(unsigned worker) {
  while (auto claimed = fleet_->next_claim([this] { return stopping_.load(); })) {
    const std::shared_ptr<Running> running = claim({claimed->id}, worker);
    run_guarded(claimed->id, [&] { run_started(claimed->id, claimed->from, *running); });
    metrics_.worker_idle(worker);
  }
}

void JobManager::run_guarded(const std::string& id, const std::function<void()>& run) {
  try {
    run();
  } catch (const LeaseLost& e) {
    spdlog::warn("{}; this daemon stopped it", e.what());
  } catch (const std::exception& e) {
    fail(id, e.what());
  } catch (...) {
    fail(id, "the run threw something that is not a std::exception");
  }
  std::lock_guard lock(running_mutex_);
  running_.erase(id);
}

std::shared_ptr<JobManager::Running> JobManager::claim(const QueuedJob& job, unsigned worker) {
  auto running = std::make_shared<Running>();
  running->worker = worker;
  std::lock_guard lock(running_mutex_);
  running_[job.id] = running;
  return running;
}

void JobManager::run(const QueuedJob& queued, Running& running) {
  const auto stopping = [this] { return stopping_.load(); };
  // Not started before the daemon stops: still queued in the store, the next start runs it.
  std::optional<JobCheckpoint> from;
  const auto start = [&] { from = store_.start(queued.id, unix_now()); };
  if (!persist(queued.id, JobState::queued, start, stopping)) return;
  run_started(queued.id, from, running);
}

void JobManager::run_started(const std::string& id, const std::optional<JobCheckpoint>& from,
                             Running& running) {
  const JobRecord job = get_with_texts(id);
  const auto stopping = [this] { return stopping_.load(); };
  hub_.publish_state(job.id, JobState::running, state_line(job.id, JobState::running, ""));
  spdlog::info("job {} running (attempt {}{})", job.id, job.attempts,
               from ? ", from step " + std::to_string(from->step) : std::string());
  const auto started = std::chrono::steady_clock::now();
  Hooks hooks(*this, job.id, running, from ? from->step : 0);
  const RunOutcome outcome = job.batch.empty()
                                 ? run_scene(job.scene, hooks, from, trajectory_dir(job.id))
                                 : run_sweep_scene(job.scene, hooks, job.batch_index);
  if (running.lost) return;
  if (outcome.end != RunOutcome::End::stopped || running.cancel) {
    metrics_.job_ended(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  }
  switch (outcome.end) {
    case RunOutcome::End::completed:
      finish(job.id, JobState::succeeded, "", outcome.summary, outcome.last);
      break;
    case RunOutcome::End::failed:
      finish(job.id, JobState::failed, outcome.error, "");
      break;
    case RunOutcome::End::stopped:
      if (running.cancel) {
        finish(job.id, JobState::cancelled, "", outcome.summary);
      } else if (persist(
                     job.id, JobState::running, [&] { store_.requeue(job.id, outcome.last); },
                     stopping)) {
        spdlog::info("job {} stopped by shutdown at step {}, re-queued", job.id,
                     outcome.last ? outcome.last->step : 0);
      }
      break;
  }
}

// The end of a job is announced only once the store holds it. If the daemon stops before the
// store has room for it, the job stays running there and the next start runs it again.
void JobManager::finish(const std::string& id, JobState state, const std::string& error,
                        const std::string& summary, const std::optional<JobCheckpoint>& last) {
  std::int64_t pruned = 0;
  const auto write = [&] {
    pruned = store_.finish(id, state, unix_now(), error, summary, policy_.keep_finished, last);
  };
  if (!persist(id, JobState::running, write, [this] { return stopping_.load(); })) {
    spdlog::warn("job {}: the store did not record that it {}; the next start runs it again", id,
                 to_string(state));
    return;
  }
  hub_.publish_state(id, state, state_line(id, state, error));
  spdlog::info("job {} {}{}{}", id, to_string(state), error.empty() ? "" : ": ", error);
  log_pruned(pruned);
}

// What the store itself refuses (a damaged page) is logged: the worker goes on to the next job.
void JobManager::fail(const std::string& id, const std::string& why) {
  spdlog::error("job {}: {}", id, why);
  try {
    finish(id, JobState::failed, why, "");
  } catch (const std::exception& e) {
    spdlog::error("job {}: its failure could not be recorded either: {}", id, e.what());
  }
}

// While the store takes no writes the job waits, paused, which its status and its watchers are
// told; each commit elsewhere (a deletion makes room) or policy_.store_retry tries the write again.
bool JobManager::persist(const std::string& id, JobState state, const std::function<void()>& write,
                         const std::function<bool()>& give_up) {
  for (bool paused = false;; store_.wait_for_commit(policy_.store_retry)) {
    try {
      write();
      if (paused) set_paused(id, state, std::nullopt);
      return true;
    } catch (const StoreUnwritable& e) {
      if (!paused)
        set_paused(id, state, std::string("waiting for the store to take writes: ") + e.what());
      paused = true;
    }
    if (give_up()) return false;
  }
}

void JobManager::set_paused(const std::string& id, JobState state,
                            std::optional<std::string> reason) {
  const SharedLine notice = reason ? paused_line(id, state, *reason) : nullptr;
  {
    std::lock_guard lock(running_mutex_);
    if (const auto it = running_.find(id); it != running_.end()) {
      it->second->paused = reason;
      it->second->pause_notice = notice;
    }
  }
  hub_.publish_state(id, state, notice ? notice : state_line(id, state, ""));
  if (reason) spdlog::warn("job {} paused: {}", id, *reason);
}

// At start; afterwards each job's end applies the retention in the same transaction.
void JobManager::apply_retention() {
  if (policy_.keep_finished <= 0) return;
  try {
    log_pruned(store_.prune(policy_.keep_finished));
  } catch (const std::exception& e) {
    spdlog::warn("retention: {}", e.what());
  }
}

void JobManager::log_pruned(std::int64_t pruned) const {
  if (pruned > 0) {
    spdlog::info("deleted {} finished job(s) beyond the {} kept", pruned, policy_.keep_finished);
    prune_trajectories();
  }
}

void JobManager::stop() {
  stopping_ = true;
  queue_.close();
  if (fleet_) fleet_->wake();
}

Fleet::Local JobManager::fleet_local() {
  const auto flag = [this](const std::string& id, std::atomic<bool> Running::*which) {
    std::lock_guard lock(running_mutex_);
    if (const auto it = running_.find(id); it != running_.end()) (*it->second).*which = true;
  };
  return {[this] {
            std::lock_guard lock(running_mutex_);
            std::vector<std::string> ids;
            for (const auto& [id, running] : running_) ids.push_back(id);
            return ids;
          },
          [flag](const std::string& id) { flag(id, &Running::cancel); },
          [flag](const std::string& id) { flag(id, &Running::lost); }};
}

std::size_t JobManager::running() const {
  std::lock_guard lock(running_mutex_);
  return running_.size();
}

}  // namespace grainstorm::server
