#include "job_manager.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <random>
#include <utility>

#include "grainstorm/protocol/frame_json.hpp"
#include "grainstorm/protocol/rpc.hpp"
#include "grainstorm/protocol/scene_json.hpp"
#include "job_runner.hpp"
#include "notifications.hpp"

namespace grainstorm::server {
namespace {

using nlohmann::json;
namespace rpc = protocol::rpc;

Scene parse_scene_param(const json& doc) {
  try {
    return protocol::parse_scene(doc);
  } catch (const protocol::ValidationError& e) {
    throw rpc::invalid_params("/scene" + e.path(), e.reason());
  }
}

void check_limit(std::int64_t value, std::int64_t limit, const char* path, const char* what) {
  if (value <= limit) return;
  throw rpc::Error(rpc::code::limit_exceeded, rpc::message_for(rpc::code::limit_exceeded),
                   json{{"path", path},
                        {"reason", std::to_string(value) + " " + what +
                                       " exceed this server's limit of " + std::to_string(limit)},
                        {"limit", limit}});
}

}  // namespace

// Stores and fans out the frames of one run; frames are encoded once for all watchers.
class JobManager::Hooks final : public RunHooks {
 public:
  Hooks(JobManager& manager, std::string id, Running& running)
      : manager_(manager), id_(std::move(id)), running_(running) {}

  void on_frame(std::int64_t seq, std::int64_t step, std::string frame_json) override {
    manager_.store_.add_frame(id_, seq, step, frame_json);
    manager_.hub_.publish_frame(id_, seq, frame_line(id_, frame_json));
  }
  bool should_stop() override { return running_.cancel || manager_.stopping_; }

 private:
  JobManager& manager_;
  std::string id_;
  Running& running_;
};

JobManager::JobManager(JobStore& store, FrameHub& hub, JobQueue& queue, JobLimits limits)
    : store_(store), hub_(hub), queue_(queue), limits_(limits), next_order_(store.next_order()) {}

void JobManager::recover() {
  const auto jobs = store_.recover();
  for (const JobRecord& job : jobs) queue_.restore({job.id, job.priority, job.order});
  if (!jobs.empty()) spdlog::info("recovered {} queued job(s) from the store", jobs.size());
}

Scene JobManager::validate(const json& scene) const {
  Scene parsed = parse_scene_param(scene);
  check_limit(parsed.grains.count, limits_.max_grains, "/scene/grains/count", "grains");
  check_limit(parsed.run.steps, limits_.max_steps, "/scene/run/steps", "steps");
  check_limit(parsed.run.threads, limits_.max_threads, "/scene/run/threads", "threads");
  const std::int64_t frame_bytes = protocol::frame_bytes_bound(parsed);
  check_limit(frame_bytes, limits_.max_frame_bytes, "/scene/output",
              "bytes per frame (histogram_bins and profile slices)");
  // In double: flags may raise both factors far enough to overflow an int64.
  const double job_bytes =
      static_cast<double>(frame_bytes) * static_cast<double>(protocol::frame_count_bound(parsed));
  check_limit(static_cast<std::int64_t>(std::min(job_bytes, 9e18)), limits_.max_job_bytes,
              "/scene/output/every", "bytes of frames in all (steps / every frames)");
  return parsed;
}

JobManager::Submission JobManager::submit(const json& scene, int priority,
                                          std::optional<std::string> id) {
  if (stopping_) throw rpc::Error(rpc::code::shutting_down, "server is shutting down");
  JobRecord job = make_record(protocol::to_json(validate(scene)), priority, id.value_or(""));

  std::lock_guard lock(submit_mutex_);
  if (id) {
    if (auto existing = store_.find(*id)) {
      if (existing->scene == job.scene) return {std::move(*existing), false};
      throw rpc::Error(rpc::code::id_conflict, "job id already used for another scene",
                       json{{"path", "/id"}, {"reason", "a job with this id has another scene"}});
    }
  } else {
    job.id = new_id();
  }
  // Only submissions push, and they hold submit_mutex_, so the room found here is still there.
  if (queue_.size() >= queue_.capacity()) {
    throw rpc::Error(rpc::code::queue_full, rpc::message_for(rpc::code::queue_full),
                     json{{"reason", "the queue holds its limit of " +
                                         std::to_string(queue_.capacity()) + " jobs"}});
  }
  job.order = next_order_++;
  store_.insert(job);
  queue_.push({job.id, job.priority, job.order});
  spdlog::info("job {} queued ({}, priority {})", job.id, job.name, job.priority);
  return {std::move(job), true};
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

JobRecord JobManager::get(std::string_view id) const {
  auto job = store_.find(id);
  if (!job) {
    throw rpc::Error(rpc::code::unknown_job, rpc::message_for(rpc::code::unknown_job),
                     json{{"path", "/id"}, {"reason", "no job \"" + std::string(id) + "\""}});
  }
  return std::move(*job);
}

JobRecord JobManager::cancel(std::string_view id) {
  const JobRecord job = get(id);
  if (is_terminal(job.state)) return job;
  if (queue_.remove(id)) {
    finish(job.id, JobState::cancelled, "", "");
    spdlog::info("job {} cancelled while queued", job.id);
  } else {
    std::lock_guard lock(running_mutex_);
    if (const auto it = running_.find(id); it != running_.end()) it->second->cancel = true;
  }
  return get(id);
}

void JobManager::work() {
  std::shared_ptr<Running> running;
  while (auto job = queue_.pop([&](const QueuedJob& j) { running = claim(j); })) {
    try {
      run(*job, running);
    } catch (const std::exception& e) {
      spdlog::error("job {}: {}", job->id, e.what());
      finish(job->id, JobState::failed, e.what(), "");
    }
    std::lock_guard lock(running_mutex_);
    running_.erase(job->id);
  }
}

std::shared_ptr<JobManager::Running> JobManager::claim(const QueuedJob& job) {
  auto running = std::make_shared<Running>();
  std::lock_guard lock(running_mutex_);
  running_[job.id] = running;
  return running;
}

void JobManager::run(const QueuedJob& queued, const std::shared_ptr<Running>& running) {
  const JobRecord job = get(queued.id);
  store_.start(job.id, unix_now());
  hub_.publish_state(job.id, JobState::running, state_line(job.id, JobState::running, ""));
  spdlog::info("job {} running (attempt {})", job.id, job.attempts + 1);
  Hooks hooks(*this, job.id, *running);
  const RunOutcome outcome = run_scene(job.scene, hooks);
  switch (outcome.end) {
    case RunOutcome::End::completed:
      finish(job.id, JobState::succeeded, "", outcome.summary);
      break;
    case RunOutcome::End::failed:
      finish(job.id, JobState::failed, outcome.error, "");
      break;
    case RunOutcome::End::stopped:
      if (running->cancel) {
        finish(job.id, JobState::cancelled, "", outcome.summary);
      } else {
        store_.requeue(job.id);  // the daemon is stopping; the next start runs it again
        spdlog::info("job {} stopped by shutdown, re-queued", job.id);
      }
      break;
  }
}

void JobManager::finish(const std::string& id, JobState state, const std::string& error,
                        const std::string& summary) {
  store_.finish(id, state, unix_now(), error, summary);
  hub_.publish_state(id, state, state_line(id, state, error));
  spdlog::info("job {} {}{}{}", id, to_string(state), error.empty() ? "" : ": ", error);
}

void JobManager::stop() {
  stopping_ = true;
  queue_.close();
}

std::size_t JobManager::running() const {
  std::lock_guard lock(running_mutex_);
  return running_.size();
}

}  // namespace grainstorm::server
