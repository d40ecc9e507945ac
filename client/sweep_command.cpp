// grainstorm sweep BASE.json --out DIR [grid options]: a base scene over a parameter grid with an
// ensemble of seeds per point, runs in parallel (one thread per run), or with --server as a batch
// of grainstormd's (batch.submit), files as docs/cli.md lists, the same either way.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "commands.hpp"
#include "grainstorm/analysis/snapshot_io.hpp"
#include "grainstorm/analysis/sweep_grid_json.hpp"
#include "grainstorm/analysis/sweep_output.hpp"
#include "grainstorm/analysis/sweep_runner.hpp"
#include "grainstorm/protocol/scene_json.hpp"
#include "interrupt.hpp"
#include "remote_commands.hpp"
#include "rpc_client.hpp"
#include "scene_file.hpp"

namespace grainstorm::client {

namespace {

namespace fs = std::filesystem;
namespace an = grainstorm::analysis;

struct SweepOptions {
  std::string scene_file;
  std::string out_dir;
  std::string layers, qstar, rules, reentries, boxes, sides;
  an::SweepGrid grid;
  std::int64_t steps = 0, warmup = -1, every = 0;
  double until_plateau = 0.0;
  int jobs = 0;
  bool snapshots = false;
  bool series = false;
  bool force = false;
  std::string server;  // empty: run here
  std::string token_file;
};

template <class T>
std::vector<T> parse_names(const std::string& text, const char* what, T first, T second,
                           const char* first_name, const char* second_name) {
  std::vector<T> out;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (item == first_name)
      out.push_back(first);
    else if (item == second_name)
      out.push_back(second);
    else
      throw CLI::ValidationError(what, "unknown value " + item);
  }
  return out;
}

std::vector<double> numbers(const std::string& text, const char* what) {
  if (text.empty()) return {};
  try {
    return an::parse_number_list(text);
  } catch (const std::exception& e) {
    throw CLI::ValidationError(what, e.what());
  }
}

an::SweepGrid make_grid(const SweepOptions& o) {
  an::SweepGrid g = o.grid;
  g.layers = numbers(o.layers, "--layers");
  g.levitation_charge = numbers(o.qstar, "--qstar");
  g.box = numbers(o.boxes, "--box");
  if (!o.rules.empty())
    g.rules =
        parse_names(o.rules, "--rule", ChargeRule::share, ChargeRule::erase, "share", "erase");
  if (!o.reentries.empty())
    g.reentries = parse_names(o.reentries, "--reentry", Reentry::immediate, Reentry::wait,
                              "immediate", "wait");
  if (!o.sides.empty())
    g.sides = parse_names(o.sides, "--sides", Sides::periodic, Sides::walls, "periodic", "walls");
  if (o.steps > 0) g.steps = o.steps;
  if (o.warmup >= 0) g.warmup_steps = o.warmup;
  if (o.every > 0) g.every = o.every;
  if (o.until_plateau > 0) {
    g.until_plateau = Plateau{};
    g.until_plateau->tolerance = o.until_plateau;
  }
  return g;
}

// A sweep's files replace another sweep's only when asked to.
void check_out_dir(const SweepOptions& o) {
  std::error_code ec;
  if (!fs::exists(o.out_dir, ec) || o.force) return;
  if (fs::is_directory(o.out_dir, ec) && fs::is_empty(o.out_dir, ec)) return;
  std::cerr << "error: --out " << o.out_dir
            << " exists and is not empty; --force writes the sweep's files over it\n";
  exit_with(kExitUsage);
}

an::SweepPlan plan_or_exit(const SweepOptions& o) {
  check_out_dir(o);
  const Scene base = load_scene(o.scene_file);
  try {
    return an::expand(protocol::to_json(base), make_grid(o));
  } catch (const protocol::ValidationError& e) {
    std::cerr << "error: " << e.what() << '\n';
    exit_with(kExitUsage);
  }
}

std::ofstream open_out(const fs::path& file) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  return out;
}

std::string run_stem(const an::RunSpec& spec) {
  std::ostringstream s;
  s << "run-" << std::setw(4) << std::setfill('0') << spec.index << "-L" << spec.at.layers << "-Q"
    << spec.at.levitation_charge << '-' << an::rule_name(spec.at.rule) << '-'
    << an::reentry_name(spec.at.reentry) << "-box" << spec.at.box << '-'
    << an::sides_name(spec.at.sides) << "-s" << spec.seed;
  return s.str();
}

void write_snapshot(const fs::path& dir, const an::RunSpec& spec, const an::RunResult& r) {
  const an::SnapshotInfo info{spec.scene.name, r.time, spec.scene.box,
                              spec.scene.output.profile_height};
  std::ofstream vtk = open_out(dir / (run_stem(spec) + ".vtp"));
  an::write_vtp(vtk, *r.final_state, info);
  std::ofstream xyz = open_out(dir / (run_stem(spec) + ".xyz"));
  an::write_extxyz(xyz, *r.final_state, info);
}

void progress(std::size_t done, std::size_t total, const an::RunSpec& spec,
              const an::RunResult& r) {
  std::ostringstream line;
  line << '[' << done << '/' << total << "] L " << spec.at.layers << " Q* "
       << spec.at.levitation_charge << ' ' << an::rule_name(spec.at.rule) << ' '
       << an::reentry_name(spec.at.reentry) << " box " << spec.at.box << ' '
       << an::sides_name(spec.at.sides) << " seed " << spec.seed << ':';
  line << std::fixed << std::setprecision(2);
  if (const Estimate* q = r.metric("mean_abs_charge")) line << " |Q| " << q->mean;
  line << " lev " << r.metric("levitated")->mean;
  if (r.plateau_reached) line << (*r.plateau_reached ? " on plateau" : " NOT on plateau");
  line << " (" << r.steps << " steps, " << std::setprecision(1) << r.wall_seconds << " s)";
  std::cerr << line.str() << '\n';
}

// points.csv, points.json, fits.json and sweep.json; `how` says how it ran (threads or server).
void write_summaries(const fs::path& dir, const an::SweepPlan& plan, const std::string& points_csv,
                     const nlohmann::json& points, const nlohmann::json& fits, std::size_t finished,
                     nlohmann::json how) {
  open_out(dir / "points.csv") << points_csv;
  open_out(dir / "points.json") << points.dump(1) << '\n';
  open_out(dir / "fits.json") << fits.dump(1) << '\n';
  how.update({{"base", protocol::to_json(plan.runs.front().scene)},
              {"points", plan.points.size()},
              {"runs", plan.runs.size()},
              {"finished", finished}});
  open_out(dir / "sweep.json") << how.dump(1) << '\n';
}

void sweep(const SweepOptions& o) {
  const an::SweepPlan plan = plan_or_exit(o);
  const fs::path dir = o.out_dir;
  fs::create_directories(dir);
  if (o.snapshots) fs::create_directories(dir / "snapshots");
  if (o.series) fs::create_directories(dir / "series");

  an::RunnerOptions ro;
  ro.jobs =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ro.keep_final_state = o.snapshots;
  InterruptGuard interrupt;
  ro.stop = [&interrupt] { return interrupt.raised(); };
  std::cerr << "sweep: " << plan.points.size() << " points, " << plan.runs.size() << " runs, "
            << ro.jobs << " threads\n";
  const auto start = std::chrono::steady_clock::now();
  std::size_t finished = 0;
  const auto results =
      an::run_sweep(plan, ro, [&](const an::RunSpec& spec, const an::RunResult& r) {
        if (o.snapshots && r.final_state) write_snapshot(dir / "snapshots", spec, r);
        if (o.series) {
          std::ofstream s = open_out(dir / "series" / (run_stem(spec) + ".csv"));
          an::write_series_csv(s, r);
        }
        progress(++finished, plan.runs.size(), spec, r);
      });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // In run order, whatever order the threads finished them in: the same files for any -j.
  std::ofstream csv = open_out(dir / "runs.csv");
  std::ofstream jsonl = open_out(dir / "runs.jsonl");
  an::write_runs_csv_header(csv);
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].steps == 0) continue;  // not run: interrupted first
    an::write_runs_csv_row(csv, plan.runs[i], results[i]);
    jsonl << an::run_json(plan.runs[i], results[i]).dump() << '\n';
  }
  const auto points = an::aggregate(plan, results);
  std::ostringstream pcsv;
  an::write_points_csv(pcsv, points);
  write_summaries(dir, plan, pcsv.str(), an::points_json(points),
                  an::fits_json(an::fit_depth_groups(points)), finished,
                  {{"jobs", ro.jobs}, {"wall_seconds", wall}});
  std::cerr << "sweep: " << finished << " runs in " << std::fixed << std::setprecision(1) << wall
            << " s, results in " << dir.string() << '\n';
  if (interrupt.raised()) exit_with(kExitInterrupted);
}

// The batch's state while it runs: a line on stderr whenever it changed.
nlohmann::json wait_for_batch(RpcClient& client, const std::string& id, InterruptGuard& interrupt,
                              const std::string& token_file) {
  std::string last;
  bool cancelled = false;
  for (;;) {
    const nlohmann::json status = client.call("batch.status", {{"id", id}});
    const auto& s = status.at("states");
    std::ostringstream line;
    line << "batch " << id << ": " << s.at("succeeded") << " succeeded, " << s.at("running")
         << " running, " << s.at("queued") << " queued, " << s.at("failed") << " failed, "
         << s.at("cancelled") << " cancelled (" << std::fixed << std::setprecision(1)
         << 100.0 * status.at("progress").at("fraction").get<double>() << " %)";
    if (line.str() != last) std::cerr << (last = line.str()) << '\n';
    if (status.at("finished").get<bool>()) return status;
    if (interrupt.raised() && !cancelled) {
      client.call("batch.cancel", with_token({{"id", id}}, token_file));
      cancelled = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

// A sweep as a batch of grainstormd's: the same files as a local one, from its batch.result and
// batch.runs; the runs' wall times are the daemon's.
void sweep_on_server(const SweepOptions& o) {
  if (o.snapshots || o.series) {
    std::cerr << "error: --snapshots and --series need each run's grains and frame series, which "
                 "a batch does not send back; run the sweep without --server for them\n";
    exit_with(kExitUsage);
  }
  const an::SweepPlan plan = plan_or_exit(o);
  const fs::path dir = o.out_dir;
  InterruptGuard interrupt;
  const auto start = std::chrono::steady_clock::now();
  try {
    RpcClient client(server_address(o.server));
    const nlohmann::json submitted = client.call(
        "batch.submit", with_token({{"scene", protocol::to_json(load_scene(o.scene_file))},
                                    {"grid", an::to_json(make_grid(o))}},
                                   o.token_file));
    const std::string id = submitted.at("id");
    std::cerr << "sweep: " << plan.points.size() << " points, " << plan.runs.size()
              << " runs, batch " << id << " on " << server_address(o.server) << '\n';
    wait_for_batch(client, id, interrupt, o.token_file);
    const nlohmann::json result = client.call("batch.result", {{"id", id}});
    fs::create_directories(dir);
    open_out(dir / "runs.csv") << result.at("runs_csv").get<std::string>();
    std::ofstream jsonl = open_out(dir / "runs.jsonl");
    for (nlohmann::json from = 0; !from.is_null();) {
      const nlohmann::json page = client.call("batch.runs", {{"id", id}, {"from", from}});
      for (const nlohmann::json& run : page.at("runs")) jsonl << run.dump() << '\n';
      from = page.at("next");
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_summaries(dir, plan, result.at("points_csv").get<std::string>(), result.at("points"),
                    result.at("fits"), result.at("succeeded").get<std::size_t>(),
                    {{"batch", id}, {"server", server_address(o.server)}, {"wall_seconds", wall}});
    for (const nlohmann::json& f : result.at("failed")) {
      std::cerr << "run " << f.at("index") << " (" << f.at("id").get<std::string>() << ") "
                << f.at("state").get<std::string>()
                << (f.value("error", "").empty() ? "" : ": " + f.at("error").get<std::string>())
                << '\n';
    }
    std::cerr << "sweep: " << result.at("succeeded") << " runs in " << std::fixed
              << std::setprecision(1) << wall << " s, results in " << dir.string() << '\n';
    if (interrupt.raised()) exit_with(kExitInterrupted);
    if (!result.at("failed").empty()) exit_with(kExitFailure);
  } catch (const protocol::rpc::Error& e) {
    report_server_error(e);
  }
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run a scene over a parameter grid with an ensemble of seeds, in parallel");
  cmd->add_option("scene", o->scene_file, "Base scene JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out_dir, "Output directory (new or empty, unless --force)")
      ->required();
  cmd->add_flag("--force", o->force, "Write over the files of an --out directory that exists");
  cmd->add_option("--layers", o->layers, "Bed depths: list or first:last:step, e.g. 1:20:1");
  cmd->add_option("--qstar", o->qstar, "Levitation charges Q* (effects.field.levitation_charge)");
  cmd->add_option("--rule", o->rules, "Neutralization rules: share,erase");
  cmd->add_option("--reentry", o->reentries, "Levitation removal's re-entry: immediate,wait");
  cmd->add_option("--box", o->boxes, "Square box sizes (box.x = box.y), e.g. 8,11,13");
  cmd->add_option("--sides", o->sides, "periodic,walls");
  cmd->add_option("--seeds", o->grid.seeds, "Runs per point (seeds first-seed, first-seed+1, ...)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--first-seed", o->grid.first_seed, "First seed of each ensemble");
  cmd->add_option("--steps", o->steps, "Override run.steps (with --until-plateau: the cap)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--until-plateau", o->until_plateau,
                  "End each run once mean |Q| is on its plateau within this relative tolerance "
                  "(run.until.plateau; runs.csv says which runs reached it)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--warmup", o->warmup, "Override run.warmup_steps")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--every", o->every, "Override output.every")->check(CLI::PositiveNumber);
  cmd->add_option("-j,--jobs", o->jobs, "Parallel runs (default: hardware threads)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--snapshots", o->snapshots,
                "Write each run's final grains to snapshots/*.vtp and *.xyz");
  cmd->add_flag("--series", o->series, "Write each run's frame series to series/*.csv");
  cmd->add_option("--server", o->server,
                  "Run it on grainstormd HOST:PORT as a batch (batch.submit); the same files");
  cmd->add_option("--token-file", o->token_file,
                  "With --server: file with the server's token (or $GRAINSTORM_TOKEN)")
      ->check(CLI::ExistingFile);
  cmd->callback([o] {
    if (o->server.empty()) {
      sweep(*o);
    } else {
      sweep_on_server(*o);
    }
  });
}

}  // namespace grainstorm::client
