#include "job_runner.hpp"

#include <exception>
#include <memory>

#include "grainstorm/protocol/frame_json.hpp"
#include "grainstorm/protocol/scene_json.hpp"
#include "grainstorm/simulation.hpp"

namespace grainstorm::server {
namespace {

class HookObserver final : public Observer {
 public:
  HookObserver(RunHooks& hooks, std::int64_t frames) : hooks_(hooks), frames_(frames) {}
  void on_frame(const Frame& frame) override {
    hooks_.on_frame(frame.seq, frame.step, protocol::to_json(frame).dump());
    frames_ = frame.seq + 1;
  }
  void at_step(const Simulation& sim) override {
    if (hooks_.checkpoint_due(sim.step())) hooks_.on_checkpoint(checkpoint(sim));
  }
  bool should_stop() override { return hooks_.should_stop(); }

  JobCheckpoint checkpoint(const Simulation& sim) const {
    return {sim.step(), frames_, sim.checkpoint()};
  }

 private:
  RunHooks& hooks_;
  std::int64_t frames_;
};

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
                     const std::optional<JobCheckpoint>& from) {
  RunOutcome outcome;
  try {
    const Scene scene = protocol::parse_scene_text(scene_json);
    const auto sim = simulation(scene, from);
    HookObserver observer(hooks, from ? from->frames : 0);
    const Summary summary = sim->run(observer);
    outcome.summary = protocol::to_json(summary, scene).dump();
    outcome.end = summary.stopped ? RunOutcome::End::stopped : RunOutcome::End::completed;
    outcome.last = observer.checkpoint(*sim);
  } catch (const std::exception& e) {
    outcome.end = RunOutcome::End::failed;
    outcome.error = e.what();
  } catch (...) {
    outcome.end = RunOutcome::End::failed;
    outcome.error = "the run threw something that is not a std::exception";
  }
  return outcome;
}

}  // namespace grainstorm::server
