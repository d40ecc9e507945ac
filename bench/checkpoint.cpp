// What checkpoints cost: for paper beds of 540 to 54 000 grains (the bed of scenes/bed-540.json,
// its box widened to keep the depth), the checkpoint's size, the time to take it, to write it as
// `grainstorm run --checkpoint-every` does (write, fsync, rename) and as grainstormd does (a blob
// in its SQLite store, WAL, synchronous=NORMAL), and to resume from it; then grainstormd's
// default interval ("5s": 5 s, or 200 times a checkpoint's cost if longer) and the share of the
// run's time the checkpoints take at it. Last, measured directly on the 5 400-grain bed: runs
// checkpointed every 5 s and every second against runs without, alternated, as throughput ratios.
// Usage: checkpoint [SCENE.json] [SECONDS]
#include <fcntl.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "grainstorm/protocol/checkpoint_interval.hpp"
#include "grainstorm/protocol/scene_json.hpp"
#include "grainstorm/simulation.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using grainstorm::Scene;
using grainstorm::Simulation;

double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// As the CLI writes it: a temporary file, fsync, rename over the old one.
void write_synced(const std::filesystem::path& file, const std::string& bytes) {
  const auto temporary = file.string() + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0 || ::write(fd, bytes.data(), bytes.size()) != static_cast<ssize_t>(bytes.size()) ||
      ::fsync(fd) != 0) {
    std::perror("write");
    std::exit(1);
  }
  ::close(fd);
  std::filesystem::rename(temporary, file);
}

// A store like grainstormd's, with its checkpoints table.
class Store {
 public:
  explicit Store(const std::filesystem::path& file) {
    if (sqlite3_open(file.c_str(), &db_) != SQLITE_OK) std::exit(1);
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");
    exec(
        "CREATE TABLE IF NOT EXISTS checkpoints (job_id TEXT PRIMARY KEY, step INTEGER, "
        "frames INTEGER, body BLOB)");
  }
  ~Store() { sqlite3_close(db_); }
  void put(const std::string& body) {
    sqlite3_stmt* st = nullptr;
    sqlite3_prepare_v2(db_, "INSERT OR REPLACE INTO checkpoints VALUES ('j', 0, 0, ?)", -1, &st,
                       nullptr);
    sqlite3_bind_blob64(st, 1, body.data(), body.size(), SQLITE_TRANSIENT);
    if (sqlite3_step(st) != SQLITE_DONE) std::exit(1);
    sqlite3_finalize(st);
  }

 private:
  void exec(const char* sql) {
    if (sqlite3_exec(db_, sql, nullptr, nullptr, nullptr) != SQLITE_OK) std::exit(1);
  }
  sqlite3* db_ = nullptr;
};

Scene bed(const Scene& base, std::int64_t grains) {
  Scene s = base;
  const double side = base.box.x * std::sqrt(static_cast<double>(grains) / base.grains.count);
  s.box.x = s.box.y = side;
  s.grains.count = grains;
  s.run.warmup_steps = 0;
  return s;
}

struct Quiet : grainstorm::Observer {
  void on_frame(const grainstorm::Frame&) override {}
};

// Writes a checkpoint whenever `interval` says so (none without one), as the CLI does.
struct Checkpointer : Quiet {
  Checkpointer(const char* interval, std::filesystem::path file) : file_(std::move(file)) {
    if (interval) interval_ = grainstorm::protocol::CheckpointInterval::parse(interval);
  }
  void at_step(const Simulation& sim) override {
    if (!interval_ || !interval_->due(sim.step())) return;
    write_synced(file_, sim.checkpoint());
    ++written;
  }
  int written = 0;

 private:
  std::optional<grainstorm::protocol::CheckpointInterval> interval_;
  std::filesystem::path file_;
};

double throughput(const Scene& scene, const char* interval, const std::filesystem::path& file,
                  int& written) {
  Simulation sim(scene);
  Checkpointer observer(interval, file);
  const double rate = sim.run(observer).particle_steps_per_second;
  written += observer.written;
  return rate;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : GRAINSTORM_SCENES_DIR "/bed-540.json";
  const double seconds = argc > 2 ? std::stod(argv[2]) : 6.0;
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const Scene base = grainstorm::protocol::parse_scene_text(text.str());
  const auto dir = std::filesystem::temp_directory_path() / "grainstorm-bench-checkpoint";
  std::filesystem::create_directories(dir);
  const auto file = dir / "checkpoint.bin";

  Store store(dir / "store.db");
  std::printf("%7s %10s %7s %8s %8s %9s %9s %8s %10s %8s\n", "grains", "bytes", "B/grain",
              "take ms", "file ms", "sqlite ms", "resume ms", "step ms", "interval s", "cost");
  for (const std::int64_t n : {540, 5400, 54000}) {
    Scene s = bed(base, n);
    Simulation sim(s);
    sim.advance(2000);  // a bed in motion: contacts, strays, removals
    std::vector<double> take, write, put, resume;
    std::string checkpoint;
    for (int k = 0; k < 5; ++k) {
      auto t = Clock::now();
      checkpoint = sim.checkpoint();
      take.push_back(since(t));
      t = Clock::now();
      write_synced(file, checkpoint);
      write.push_back(since(t));
      t = Clock::now();
      store.put(checkpoint);
      put.push_back(since(t));
      t = Clock::now();
      Simulation resumed(s, checkpoint);
      resume.push_back(since(t));
    }
    const auto t = Clock::now();
    sim.advance(200);
    const double step = since(t) / 200.0;
    const double daemon_cost = median(take) + median(put);
    const double interval =
        std::max(5.0, grainstorm::protocol::CheckpointInterval::kCostShare * daemon_cost);
    std::printf("%7lld %10zu %7.0f %8.2f %8.2f %9.2f %9.2f %8.3f %10.1f %7.3f%%\n",
                static_cast<long long>(n), checkpoint.size(),
                static_cast<double>(checkpoint.size()) / static_cast<double>(n), 1e3 * median(take),
                1e3 * median(write), 1e3 * median(put), 1e3 * median(resume), 1e3 * step, interval,
                100.0 * daemon_cost / interval);
  }

  // Directly: none, one every 5 s and one every second, alternated, each run `seconds` long.
  Scene s = bed(base, 5400);
  {
    Simulation probe(s);
    const auto t = Clock::now();
    probe.advance(100);
    s.run.steps = static_cast<std::int64_t>(seconds / (since(t) / 100.0));
  }
  const char* intervals[] = {nullptr, "5s", "1s"};
  std::vector<double> rates[3];
  int written[3] = {};
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) rates[k].push_back(throughput(s, intervals[k], file, written[k]));
  }
  std::printf(
      "5400 grains, %lld steps a run, medians of 3 alternated runs: %.4g particle-steps/s "
      "without checkpoints; every 5 s (%d written) %.4f of it; every 1 s (%d written) "
      "%.4f\n",
      static_cast<long long>(s.run.steps), median(rates[0]), written[1],
      median(rates[1]) / median(rates[0]), written[2], median(rates[2]) / median(rates[0]));
  std::filesystem::remove_all(dir);
  return 0;
}
