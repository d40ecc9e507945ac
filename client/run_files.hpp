#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "grainstorm/frame.hpp"
#include "grainstorm/scene.hpp"

namespace grainstorm::client {

// `run --out DIR`: DIR/scene.json (the completed scene), DIR/frames.jsonl growing frame by frame
// (an interrupted or crashed run still leaves what it produced), DIR/summary.json at the end and,
// with checkpoints, DIR/checkpoint.bin. Write failures throw std::runtime_error.
class RunFiles {
 public:
  // A new run: frames.jsonl and scene.json written afresh, summary.json removed.
  static RunFiles create(const std::filesystem::path& dir, const Scene& scene);
  // A run that goes on: frames.jsonl cut to its first `frames` frames (those a checkpoint holds),
  // which must be there with seq 0, 1, ...; the scene rewritten (extend changes run.steps).
  static RunFiles reopen(const std::filesystem::path& dir, const Scene& scene, std::int64_t frames);
  RunFiles(RunFiles&& other) noexcept;
  ~RunFiles();

  void write_frame(const Frame& frame);
  void write_summary(const Summary& summary, const Scene& scene);
  // Replaces DIR/checkpoint.bin in one step, once every frame written so far is on disk: a crash
  // at any moment leaves the previous checkpoint or this one, and the frames it counts.
  void write_checkpoint(const std::string& checkpoint);

  static std::filesystem::path checkpoint_path(const std::filesystem::path& dir) {
    return dir / "checkpoint.bin";
  }

 private:
  RunFiles(std::filesystem::path dir, int frames_fd);

  std::filesystem::path dir_;
  int frames_fd_;
};

}  // namespace grainstorm::client
