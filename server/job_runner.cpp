#include "job_runner.hpp"

#include <exception>

#include "grainstorm/protocol/frame_json.hpp"
#include "grainstorm/protocol/scene_json.hpp"
#include "grainstorm/simulation.hpp"

namespace grainstorm::server {
namespace {

class HookObserver final : public Observer {
 public:
  explicit HookObserver(RunHooks& hooks) : hooks_(hooks) {}
  void on_frame(const Frame& frame) override {
    hooks_.on_frame(frame.seq, frame.step, protocol::to_json(frame).dump());
  }
  bool should_stop() override { return hooks_.should_stop(); }

 private:
  RunHooks& hooks_;
};

}  // namespace

RunOutcome run_scene(std::string_view scene_json, RunHooks& hooks) {
  RunOutcome outcome;
  try {
    const Scene scene = protocol::parse_scene_text(scene_json);
    Simulation simulation(scene);
    HookObserver observer(hooks);
    const Summary summary = simulation.run(observer);
    outcome.summary = protocol::to_json(summary, scene).dump();
    outcome.end = summary.stopped ? RunOutcome::End::stopped : RunOutcome::End::completed;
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
