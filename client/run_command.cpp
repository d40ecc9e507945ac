// grainstorm run SCENE.json [--out DIR] [--json] [--checkpoint-every N|Ts]: one scene, in-process,
// no daemon. grainstorm resume DIR and grainstorm extend DIR --steps M go on with a run written by
// `run --out DIR --checkpoint-every ...` from its checkpoint.
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "file_io.hpp"
#include "grainstorm/analysis/trajectory.hpp"
#include "grainstorm/protocol/checkpoint_interval.hpp"
#include "grainstorm/protocol/frame_json.hpp"
#include "grainstorm/simulation.hpp"
#include "human_output.hpp"
#include "interrupt.hpp"
#include "progress_bar.hpp"
#include "remote_commands.hpp"
#include "run_files.hpp"
#include "scene_file.hpp"

namespace grainstorm::client {

namespace {

using protocol::CheckpointInterval;

struct RunOptions {
  std::string scene_file;
  std::string out_dir;
  std::string checkpoint_every;
  std::int64_t extra_steps = 0;  // extend
  std::string server;            // extend of a daemon's job
  std::string token_file;
  bool json = false;
};

// Streams every frame to stdout (human or JSON lines) and to --out, writes the checkpoints that
// are due, and turns SIGINT into a stop at the next step boundary.
class RunObserver : public Observer {
 public:
  RunObserver(const RunOptions& opts, const Scene& scene, RunFiles* files,
              std::optional<CheckpointInterval> interval,
              std::unique_ptr<analysis::TrajectoryRecorder> trajectory)
      : json_(opts.json),
        files_(files),
        interval_(std::move(interval)),
        trajectory_(std::move(trajectory)),
        bar_(scene.run.steps) {}

  void on_frame(const Frame& frame) override {
    bar_.clear();
    std::cout << (json_ ? protocol::to_json(frame).dump() : frame_line(frame)) << '\n'
              << std::flush;
    if (files_) files_->write_frame(frame);
    bar_.draw(frame.step);
  }

  // The trajectory's frames reach the disk before a checkpoint that counts them.
  void at_step(const Simulation& sim) override {
    if (trajectory_) trajectory_->record(sim);
    if (interval_ && interval_->due(sim.step())) checkpoint(sim);
  }

  bool should_stop() override { return interrupt_.raised(); }

  // At the end, stopped or not: the checkpoint that `resume` or `extend` goes on from; a run that
  // ended (not stopped) adds its last step to the trajectory.
  void finish(const Simulation& sim, bool stopped) {
    bar_.clear();
    if (trajectory_ && !stopped) trajectory_->record(sim, true);
    if (interval_) checkpoint(sim);
  }
  void abandon() { bar_.clear(); }

 private:
  void checkpoint(const Simulation& sim) {
    if (trajectory_) trajectory_->sync();
    files_->write_checkpoint(sim.checkpoint());
  }

  bool json_;
  RunFiles* files_;
  std::optional<CheckpointInterval> interval_;
  std::unique_ptr<analysis::TrajectoryRecorder> trajectory_;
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

[[noreturn]] void refuse(const std::string& reason) {
  std::cerr << "error: " << reason << '\n';
  exit_with(kExitUsage);
}

// The interval a run directory was checkpointed at, in DIR/checkpointing.json, so that `resume`
// and `extend` go on with it.
std::filesystem::path interval_path(const std::filesystem::path& dir) {
  return dir / "checkpointing.json";
}
void record_interval(const std::filesystem::path& dir, const CheckpointInterval& interval) {
  write_file_atomically(interval_path(dir),
                        nlohmann::json{{"every", interval.text()}}.dump() + "\n");
}
std::optional<CheckpointInterval> recorded_interval(const std::filesystem::path& dir) {
  if (!std::filesystem::exists(interval_path(dir))) return std::nullopt;
  const auto record = nlohmann::json::parse(read_file(interval_path(dir)), nullptr, false);
  if (!record.is_object() || !record.contains("every") || !record["every"].is_string())
    refuse(interval_path(dir).string() + " is not {\"every\": \"N\" or \"Ts\"}");
  return CheckpointInterval::parse(record["every"].get<std::string>());
}

// --checkpoint-every's interval; a bad one is a usage error.
CheckpointInterval parse_interval(const std::string& text) {
  try {
    return CheckpointInterval::parse(text);
  } catch (const std::invalid_argument& e) {
    refuse(std::string("--checkpoint-every: ") + e.what());
  }
}

// output.trajectory's recorder, writing to the run directory; `through_step`: the step a run
// goes on from (its trajectory keeps the frames up to there).
std::unique_ptr<analysis::TrajectoryRecorder> trajectory_recorder(
    const Scene& scene, const std::string& dir, std::optional<std::int64_t> through_step) {
  try {
    return analysis::record_trajectory(scene, dir, through_step);
  } catch (const std::exception& e) {
    refuse(e.what());
  }
}

// Runs `simulation` to its end, writing frames, checkpoints, the trajectory and the summary.
void execute(const RunOptions& opts, Simulation& simulation, const Scene& scene, RunFiles* files,
             std::optional<CheckpointInterval> interval, std::optional<std::int64_t> from_step) {
  RunObserver observer(opts, scene, files, std::move(interval),
                       trajectory_recorder(scene, opts.out_dir, from_step));
  Summary summary;
  try {
    summary = simulation.run(observer);
  } catch (const SimulationFailure& e) {
    // The frames so far are on stdout and in --out; a failed run has no summary.
    observer.abandon();
    std::cerr << "error: " << e.what() << '\n';
    exit_with(kExitFailure);
  }
  observer.finish(simulation, summary.stopped);
  if (files) files->write_summary(summary, scene);
  report(opts, summary, scene);
  if (summary.stopped) exit_with(kExitInterrupted);
}

void run(const RunOptions& opts) {
  const Scene scene = load_scene(opts.scene_file);
  std::optional<CheckpointInterval> interval;
  if (!opts.checkpoint_every.empty()) {
    if (opts.out_dir.empty()) refuse("--checkpoint-every needs --out DIR to write them to");
    interval = parse_interval(opts.checkpoint_every);
  }
  if (scene.output.trajectory && opts.out_dir.empty())
    refuse("output.trajectory needs --out DIR to write the trajectory to");
  std::optional<RunFiles> files;
  if (!opts.out_dir.empty()) files.emplace(RunFiles::create(opts.out_dir, scene));
  if (interval) record_interval(opts.out_dir, *interval);
  Simulation simulation(scene);
  execute(opts, simulation, scene, files ? &*files : nullptr, std::move(interval), std::nullopt);
}

// The run directory's scene, checkpoint and summary (if it finished), checked.
struct RunDirectory {
  Scene scene;
  std::string checkpoint;
  CheckpointInfo info;
  std::optional<nlohmann::json> summary;
};

RunDirectory open_run_directory(const std::filesystem::path& dir) {
  RunDirectory d;
  d.scene = load_scene((dir / "scene.json").string());
  const auto checkpoint = RunFiles::checkpoint_path(dir);
  if (!std::filesystem::exists(checkpoint))
    refuse(checkpoint.string() + " does not exist (the run was made without --checkpoint-every)");
  d.checkpoint = read_file(checkpoint);
  try {
    d.info = inspect_checkpoint(d.checkpoint);
  } catch (const CheckpointError& e) {
    refuse(checkpoint.string() + ": " + e.what());
  }
  if (std::filesystem::exists(dir / "summary.json")) {
    d.summary = nlohmann::json::parse(read_file(dir / "summary.json"), nullptr, false);
    if (d.summary->is_discarded()) d.summary.reset();
  }
  return d;
}

// Goes on from the directory's checkpoint under `scene`: nothing in the directory changes before
// the checkpoint has been accepted.
void go_on(const RunOptions& opts, const RunDirectory& d, const Scene& scene) {
  std::optional<Simulation> simulation;
  try {
    simulation.emplace(scene, d.checkpoint);
  } catch (const CheckpointError& e) {
    refuse(RunFiles::checkpoint_path(opts.out_dir).string() + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    refuse(e.what());
  }
  std::optional<CheckpointInterval> interval = opts.checkpoint_every.empty()
                                                   ? recorded_interval(opts.out_dir)
                                                   : parse_interval(opts.checkpoint_every);
  if (!interval) interval = CheckpointInterval::parse(std::to_string(scene.output.every));
  std::optional<RunFiles> files;
  try {
    files.emplace(RunFiles::reopen(opts.out_dir, scene, d.info.frames));
  } catch (const std::runtime_error& e) {
    refuse(e.what());
  }
  if (!opts.checkpoint_every.empty()) record_interval(opts.out_dir, *interval);
  std::cerr << "grainstorm: " << opts.out_dir << ": going on from step " << d.info.step << " of "
            << scene.run.steps << '\n';
  execute(opts, *simulation, scene, &*files, std::move(interval), d.info.step);
}

bool finished(const RunDirectory& d) {
  return d.summary && !d.summary->value("stopped", false);
}

void resume(const RunOptions& opts) {
  const RunDirectory d = open_run_directory(opts.out_dir);
  if (finished(d))
    refuse(opts.out_dir + ": the run is finished; `grainstorm extend " + opts.out_dir +
           " --steps M` runs it M steps longer");
  go_on(opts, d, d.scene);
}

void extend(const RunOptions& opts) {
  if (!opts.server.empty()) {
    extend_job(opts.server, opts.token_file, opts.out_dir, opts.extra_steps, opts.json);
    return;
  }
  if (!std::filesystem::is_directory(opts.out_dir))
    refuse(opts.out_dir + " is not a run directory (a job id needs --server)");
  const RunDirectory d = open_run_directory(opts.out_dir);
  if (!finished(d) || d.info.step < d.scene.run.steps) {
    const bool on_plateau = d.summary && d.summary->contains("plateau") &&
                            (*d.summary)["plateau"].value("reached", false);
    if (on_plateau)
      refuse(opts.out_dir + ": the run ended on its plateau (run.until.plateau) at step " +
             std::to_string(d.info.step) + "; a longer run would end there too");
    refuse(opts.out_dir + ": the run did not finish; `grainstorm resume " + opts.out_dir +
           "` goes on with it");
  }
  if (opts.extra_steps > INT64_MAX - d.scene.run.steps) refuse("--steps: too many steps");
  Scene longer = d.scene;
  longer.run.steps += opts.extra_steps;
  go_on(opts, d, longer);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run one scene in this process (no daemon needed)");
  cmd->add_option("scene", opts->scene_file, "Scene JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opts->out_dir,
                  "Write DIR/scene.json, DIR/frames.jsonl, DIR/summary.json and, with "
                  "output.trajectory, DIR/trajectory.gsd or .lammpstrj");
  cmd->add_option("--checkpoint-every", opts->checkpoint_every,
                  "Write DIR/checkpoint.bin every N steps, or every T seconds with 'Ts'");
  cmd->add_flag("--json", opts->json,
                "One JSON object per line: the frames, then {\"summary\": ...}");
  cmd->callback([opts] { run(*opts); });
}

void add_resume_commands(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* resume_cmd =
      app.add_subcommand("resume", "Go on with an unfinished `run --out DIR` from its checkpoint");
  resume_cmd->add_option("dir", opts->out_dir, "The run's --out directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  resume_cmd->add_option("--checkpoint-every", opts->checkpoint_every,
                         "Another checkpoint interval (N steps or 'Ts')");
  resume_cmd->add_flag("--json", opts->json, "Frames and summary as JSON lines");
  resume_cmd->callback([opts] { resume(*opts); });

  CLI::App* extend_cmd = app.add_subcommand(
      "extend", "Run a finished `run --out DIR`, or with --server a succeeded job, M steps longer");
  extend_cmd->add_option("target", opts->out_dir, "The run's --out directory, or a job id")
      ->required();
  extend_cmd->add_option("--server", opts->server,
                         "grainstormd HOST:PORT: TARGET is a job id there (job.extend)");
  extend_cmd->add_option("--token-file", opts->token_file,
                         "File with the server's token (or $GRAINSTORM_TOKEN)");
  extend_cmd->add_option("--steps", opts->extra_steps, "Steps to add")
      ->required()
      ->check(CLI::PositiveNumber);
  extend_cmd->add_option("--checkpoint-every", opts->checkpoint_every,
                         "Another checkpoint interval (N steps or 'Ts')");
  extend_cmd->add_flag("--json", opts->json, "Frames and summary as JSON lines");
  extend_cmd->callback([opts] { extend(*opts); });
}

}  // namespace grainstorm::client
