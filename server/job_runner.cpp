#include "job_runner.hpp"

#include <exception>
#include <functional>
#include <memory>

#include "grainstorm/analysis/run_probe.hpp"
#include "grainstorm/analysis/sweep_output.hpp"
#include "grainstorm/analysis/trajectory.hpp"
#include "grainstorm/protocol/frame_json.hpp"
#include "grainstorm/protocol/scene_json.hpp"
#include "grainstorm/simulation.hpp"

namespace grainstorm::server {
namespace {

// With `probe`, each frame goes to it too, and no checkpoints are taken. With `trajectory`, its
// frames reach the disk before a checkpoint that counts them.
class HookObserver final : public Observer {
 public:
  HookObserver(RunHooks& hooks, std::int64_t frames, Observer* probe = nullptr,
               analysis::TrajectoryRecorder* trajectory = nullptr)
      : hooks_(hooks), frames_(frames), probe_(probe), trajectory_(trajectory) {}
  void on_frame(const Frame& frame) override {
    if (probe_ != nullptr) probe_->on_frame(frame);
    hooks_.on_frame(frame.seq, frame.step, frame.grains, protocol::to_json(frame).dump());
    frames_ = frame.seq + 1;
  }
  void at_step(const Simulation& sim) override {
    if (trajectory_ != nullptr) trajectory_->record(sim);
    if (probe_ == nullptr && hooks_.checkpoint_due(sim.step())) {
      if (trajectory_ != nullptr) trajectory_->sync();
      hooks_.on_checkpoint(checkpoint(sim));
    }
  }
  bool should_stop() override { return hooks_.should_stop(); }

  JobCheckpoint checkpoint(const Simulation& sim) const {
    return {sim.step(), frames_, sim.checkpoint()};
  }

 private:
  RunHooks& hooks_;
  std::int64_t frames_;
  Observer* probe_;
  analysis::TrajectoryRecorder* trajectory_;
};

// Runs `body` and turns what it throws into a failed outcome.
RunOutcome guarded(const std::function<void(RunOutcome&)>& body) {
  RunOutcome outcome;
  try {
    body(outcome);
  } catch (const std::exception& e) {
    outcome.end = RunOutcome::End::failed;
    outcome.error = e.what();
  } catch (...) {
    outcome.end = RunOutcome::End::failed;
    outcome.error = "the run threw something that is not a std::exception";
  }
  return outcome;
}

std::unique_ptr<Simulation> simulation(const Scene& scene,
                                       const std::optional<JobCheckpoint>& from) {
  if (!from) return std::make_unique<Simulation>(scene);
  try {
    return std::make_unique<Simulation>(scene, from->body);
  } catch (const CheckpointError& e) {
    throw CheckpointError("cannot go on from the checkpoint at step " + std::to_string(from->step) +
                          ": " + e.what());
  }
}

}  // namespace

RunOutcome run_scene(std::string_view scene_json, RunHooks& hooks,
                     const std::optional<JobCheckpoint>& from,
                     const std::filesystem::path& trajectory_dir) {
  return guarded([&](RunOutcome& outcome) {
    const Scene scene = protocol::parse_scene_text(scene_json);
    const auto sim = simulation(scene, from);
    const auto trajectory_recorder =
        trajectory_dir.empty()
            ? nullptr
            : analysis::record_trajectory(scene, trajectory_dir,
                                          from ? std::optional(from->step) : std::nullopt);
    HookObserver observer(hooks, from ? from->frames : 0, nullptr, trajectory_recorder.get());
    const Summary summary = sim->run(observer);
    if (trajectory_recorder) {
      if (!summary.stopped) trajectory_recorder->record(*sim, true);
      trajectory_recorder->sync();
    }
    outcome.summary = protocol::to_json(summary, scene).dump();
    outcome.end = summary.stopped ? RunOutcome::End::stopped : RunOutcome::End::completed;
    outcome.last = observer.checkpoint(*sim);
  });
}

RunOutcome run_sweep_scene(std::string_view scene_json, RunHooks& hooks, std::int64_t index) {
  return guarded([&](RunOutcome& outcome) {
    const Scene scene = protocol::parse_scene_text(scene_json);
    Simulation sim(scene);
    analysis::RunProbe probe(sim);
    HookObserver observer(hooks, 0, &probe);
    const Summary summary = sim.run(observer);
    analysis::RunResult measured = probe.result(summary);
    measured.index = static_cast<int>(index);
    nlohmann::json out = protocol::to_json(summary, scene);
    out["sweep_run"] = analysis::result_json(measured);
    outcome.summary = out.dump();
    outcome.end = summary.stopped ? RunOutcome::End::stopped : RunOutcome::End::completed;
  });
}

}  // namespace grainstorm::server
