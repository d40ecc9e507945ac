#pragma once

#include <filesystem>
#include <fstream>

#include "grainstorm/frame.hpp"
#include "grainstorm/scene.hpp"

namespace grainstorm::client {

// `run --out DIR`: DIR/frames.jsonl grows frame by frame, so an interrupted or crashed run still
// leaves what it produced; DIR/summary.json is written at the end. Write failures throw.
class RunFiles {
 public:
  explicit RunFiles(const std::filesystem::path& dir);

  void write_frame(const Frame& frame);
  void write_summary(const Summary& summary, const Scene& scene);

 private:
  std::filesystem::path dir_;
  std::ofstream frames_;
};

}  // namespace grainstorm::client
