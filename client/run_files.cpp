#include "run_files.hpp"

#include <stdexcept>

#include "grainstorm/protocol/frame_json.hpp"

namespace grainstorm::client {

namespace {

void check_written(const std::ostream& out, const std::filesystem::path& file) {
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

RunFiles::RunFiles(const std::filesystem::path& dir) : dir_(dir) {
  std::filesystem::create_directories(dir_);
  frames_.open(dir_ / "frames.jsonl", std::ios::trunc);
  check_written(frames_, dir_ / "frames.jsonl");
}

void RunFiles::write_frame(const Frame& frame) {
  frames_ << protocol::to_json(frame).dump() << '\n' << std::flush;
  check_written(frames_, dir_ / "frames.jsonl");
}

void RunFiles::write_summary(const Summary& summary, const Scene& scene) {
  std::ofstream out(dir_ / "summary.json", std::ios::trunc);
  out << protocol::to_json(summary, scene).dump(2) << '\n' << std::flush;
  check_written(out, dir_ / "summary.json");
}

}  // namespace grainstorm::client
