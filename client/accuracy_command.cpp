// grainstorm accuracy SCENE.json [--steps-per-contact LIST] [--stiffness LIST] [--seeds N]
//                     [--jobs N] [--json]
// What accuracy costs: the scene over ladders of resolution and stiffness (accuracy_study.hpp),
// printed as a cost table and an error table (bias against the finest setting, noise across
// seeds, * where the bias is significant), or as one JSON object.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "accuracy_study.hpp"
#include "commands.hpp"
#include "scene_file.hpp"

namespace grainstorm::client {

namespace {

struct AccuracyOptions {
  std::string scene_file;
  StudyOptions study;
  bool json = false;
};

nlohmann::json to_json(const SettingResult& r) {
  nlohmann::json values = nlohmann::json::object();
  for (int o = 0; o < kObservableCount; ++o) {
    const Comparison& c = r.errors[o];
    const auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; };
    values[observable_name(o)] = {{"mean", number(r.values[o].mean)},
                                  {"stderr", number(r.values[o].std_error)},
                                  {"bias", number(c.bias)},
                                  {"noise", number(c.noise)},
                                  {"relative_error", number(c.relative)},
                                  {"relative_noise", number(c.relative_noise)},
                                  {"significant", c.significant}};
  }
  return {{"ladder", r.ladder},
          {"steps_per_contact", r.steps_per_contact},
          {"stiffness", r.stiffness},
          {"dt", r.dt},
          {"steps", r.steps},
          {"wall_seconds", r.wall_seconds},
          {"cpu_seconds", r.cpu_seconds},
          {"particle_steps_per_second", r.particle_steps_per_second},
          {"observables", values},
          {"failures", r.failures}};
}

std::string cell(const Comparison& c) {
  if (!std::isfinite(c.relative)) return "-";
  char text[48];
  std::snprintf(text, sizeof text, "%+.2f%%%s", 100.0 * c.relative, c.significant ? "*" : "");
  return text;
}

// The noise next to each bias, so a reader sees which biases are real.
std::string noise_cell(const Comparison& c) {
  if (!std::isfinite(c.relative_noise) || c.noise == 0.0) return "";
  char text[32];
  std::snprintf(text, sizeof text, "±%.2f", 100.0 * c.relative_noise);
  return text;
}

void print_tables(const std::vector<SettingResult>& rows) {
  std::printf("%-17s %6s %8s %10s %8s %9s %9s %11s\n", "ladder", "n_c", "K", "dt", "steps",
              "wall/run", "cpu/run", "part-st/s");
  for (const auto& r : rows) {
    std::printf("%-17s %6g %8g %10.4g %8lld %8.2fs %8.2fs %11.3g%s\n", r.ladder.c_str(),
                r.steps_per_contact, r.stiffness, r.dt, static_cast<long long>(r.steps),
                r.wall_seconds, r.cpu_seconds, r.particle_steps_per_second,
                r.failures.empty() ? "" : "  (some runs failed)");
  }
  std::printf(
      "\nrelative error against the finest setting of each ladder, ± noise (standard error "
      "across seeds), * significant (|bias| > 2 noise)\n");
  std::printf("%-17s %6s %8s", "ladder", "n_c", "K");
  for (int o = 0; o < kObservableCount; ++o) std::printf(" %19s", observable_name(o));
  std::printf("\n");
  for (const auto& r : rows) {
    std::printf("%-17s %6g %8g", r.ladder.c_str(), r.steps_per_contact, r.stiffness);
    for (int o = 0; o < kObservableCount; ++o) {
      std::printf(" %19s", (cell(r.errors[o]) + noise_cell(r.errors[o])).c_str());
    }
    std::printf("\n");
  }
  for (const auto& r : rows) {
    for (const auto& f : r.failures)
      std::printf("failed: n_c %g, K %g: %s\n", r.steps_per_contact, r.stiffness, f.c_str());
  }
}

void accuracy(const AccuracyOptions& opts) {
  const Scene scene = load_scene(opts.scene_file);
  const auto rows = run_study(scene, opts.study, [](const std::string& line) {
    std::cerr << "accuracy: " << line << '\n';
  });
  if (opts.json) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& r : rows) list.push_back(to_json(r));
    std::cout << nlohmann::json{{"scene", scene.name},
                                {"grains", scene.grains.count},
                                {"seeds", opts.study.seeds},
                                {"settings", list}}
                     .dump()
              << '\n';
  } else {
    print_tables(rows);
  }
}

}  // namespace

void add_accuracy_command(CLI::App& app) {
  auto opts = std::make_shared<AccuracyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "accuracy",
      "Run a scene over ladders of steps_per_contact and stiffness: error against time");
  cmd->add_option("scene", opts->scene_file, "Scene JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--steps-per-contact", opts->study.steps_per_contact,
                  "Resolutions at the scene's stiffness")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--stiffness", opts->study.stiffness, "Stiffnesses at the scene's resolution")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--seeds", opts->study.seeds, "Seeds per setting")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--jobs", opts->study.jobs, "Runs at once (timings are cleanest with 1)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_flag("--json", opts->json, "Print one JSON object instead of tables");
  cmd->callback([opts] { accuracy(*opts); });
}

}  // namespace grainstorm::client
