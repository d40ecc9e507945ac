#include "run_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <utility>

#include "file_io.hpp"
#include "grainstorm/protocol/frame_json.hpp"
#include "grainstorm/protocol/scene_json.hpp"

namespace grainstorm::client {

namespace {

int open_frames(const std::filesystem::path& file, int flags) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | flags, 0644);
  if (fd < 0) fail_on("open", file);
  return fd;
}

// The byte length of the first `frames` lines of frames.jsonl, each a frame with the next seq.
std::uintmax_t kept_length(const std::filesystem::path& file, std::int64_t frames) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail_on("read", file);
  std::uintmax_t length = 0;
  std::string line;
  for (std::int64_t seq = 0; seq < frames; ++seq) {
    if (!std::getline(in, line) || in.eof())
      throw std::runtime_error(file.string() + " holds " + std::to_string(seq) +
                               " whole frames; the checkpoint counts " + std::to_string(frames));
    const auto frame = nlohmann::json::parse(line, nullptr, false);
    if (frame.is_discarded() || !frame.is_object() || frame.value("seq", -1) != seq)
      throw std::runtime_error(file.string() + ": line " + std::to_string(seq + 1) +
                               " is not the frame with seq " + std::to_string(seq));
    length += line.size() + 1;
  }
  return length;
}

}  // namespace

RunFiles::RunFiles(std::filesystem::path dir, int frames_fd)
    : dir_(std::move(dir)), frames_fd_(frames_fd) {}

RunFiles::RunFiles(RunFiles&& other) noexcept
    : dir_(std::move(other.dir_)), frames_fd_(std::exchange(other.frames_fd_, -1)) {}

RunFiles::~RunFiles() {
  if (frames_fd_ >= 0) ::close(frames_fd_);
}

RunFiles RunFiles::create(const std::filesystem::path& dir, const Scene& scene) {
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / "summary.json");
  std::filesystem::remove(checkpoint_path(dir));
  write_file_atomically(dir / "scene.json", protocol::to_json(scene).dump(2) + "\n");
  return RunFiles(dir, open_frames(dir / "frames.jsonl", O_TRUNC));
}

RunFiles RunFiles::reopen(const std::filesystem::path& dir, const Scene& scene,
                          std::int64_t frames) {
  const std::filesystem::path file = dir / "frames.jsonl";
  std::filesystem::resize_file(file, kept_length(file, frames));
  std::filesystem::remove(dir / "summary.json");
  write_file_atomically(dir / "scene.json", protocol::to_json(scene).dump(2) + "\n");
  return RunFiles(dir, open_frames(file, 0));
}

void RunFiles::write_frame(const Frame& frame) {
  write_all(frames_fd_, protocol::to_json(frame).dump() + "\n", dir_ / "frames.jsonl");
}

void RunFiles::write_summary(const Summary& summary, const Scene& scene) {
  write_file_atomically(dir_ / "summary.json", protocol::to_json(summary, scene).dump(2) + "\n");
}

void RunFiles::write_checkpoint(const std::string& checkpoint) {
  if (::fsync(frames_fd_) != 0) fail_on("sync", dir_ / "frames.jsonl");
  write_file_atomically(checkpoint_path(dir_), checkpoint);
}

}  // namespace grainstorm::client
