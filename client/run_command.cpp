// grainstorm run SCENE.json [--out DIR] [--json]: one scene, in-process, no daemon.
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "grainstorm/protocol/frame_json.hpp"
#include "grainstorm/simulation.hpp"
#include "human_output.hpp"
#include "interrupt.hpp"
#include "progress_bar.hpp"
#include "run_files.hpp"
#include "scene_file.hpp"

namespace grainstorm::client {

namespace {

struct RunOptions {
  std::string scene_file;
  std::string out_dir;
  bool json = false;
};

// Streams every frame to stdout (human or JSON lines) and to --out, and turns SIGINT into a stop at
// the next step boundary.
class RunObserver : public Observer {
 public:
  RunObserver(const RunOptions& opts, const Scene& scene, RunFiles* files)
      : json_(opts.json), files_(files), bar_(scene.run.steps) {}

  void on_frame(const Frame& frame) override {
    bar_.clear();
    std::cout << (json_ ? protocol::to_json(frame).dump() : frame_line(frame)) << '\n'
              << std::flush;
    if (files_) files_->write_frame(frame);
    bar_.draw(frame.step);
  }

  bool should_stop() override { return interrupt_.raised(); }

  void finish() { bar_.clear(); }

 private:
  bool json_;
  RunFiles* files_;
  ProgressBar bar_;
  InterruptGuard interrupt_;
};

void report(const RunOptions& opts, const Summary& summary, const Scene& scene) {
  if (opts.json) {
    std::cout << nlohmann::json{{"summary", protocol::to_json(summary, scene)}}.dump() << '\n';
  } else {
    print_summary(std::cout, summary);
  }
  std::cout << std::flush;
  if (summary.stopped) std::cerr << "grainstorm: interrupted at step " << summary.steps << '\n';
}

void run(const RunOptions& opts) {
  const Scene scene = load_scene(opts.scene_file);
  std::optional<RunFiles> files;
  if (!opts.out_dir.empty()) files.emplace(opts.out_dir);
  RunObserver observer(opts, scene, files ? &*files : nullptr);
  Summary summary;
  try {
    Simulation simulation(scene);
    summary = simulation.run(observer);
  } catch (const SimulationFailure& e) {
    // The frames so far are on stdout and in --out; a failed run has no summary.
    observer.finish();
    std::cerr << "error: " << e.what() << '\n';
    exit_with(kExitFailure);
  }
  observer.finish();
  if (files) files->write_summary(summary, scene);
  report(opts, summary, scene);
  if (summary.stopped) exit_with(kExitInterrupted);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run one scene in this process (no daemon needed)");
  cmd->add_option("scene", opts->scene_file, "Scene JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opts->out_dir, "Write DIR/frames.jsonl and DIR/summary.json");
  cmd->add_flag("--json", opts->json,
                "One JSON object per line: the frames, then {\"summary\": ...}");
  cmd->callback([opts] { run(*opts); });
}

}  // namespace grainstorm::client
