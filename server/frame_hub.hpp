// Fan-out of a job's live frames and state changes to its watchers.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "job.hpp"
#include "message_line.hpp"

namespace grainstorm::server {

// A watcher. Called on worker threads: implementations hand the work to their own executor and
// return at once, so a slow watcher never holds up a simulation.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void on_frame(const std::string& job_id, std::int64_t seq, SharedLine line) = 0;
  virtual void on_state(const std::string& job_id, JobState state, SharedLine line) = 0;
};

class FrameHub {
 public:
  void subscribe(const std::string& job_id, const std::shared_ptr<FrameSink>& sink);
  void unsubscribe(const std::string& job_id, const FrameSink* sink);

  void publish_frame(const std::string& job_id, std::int64_t seq, const SharedLine& line);
  // A terminal state is the job's last message: its watchers are dropped after it.
  void publish_state(const std::string& job_id, JobState state, const SharedLine& line);

  std::size_t watchers() const;
  bool watched(const std::string& job_id) const;

 private:
  // Live sinks of a job; expired ones are pruned on the way.
  std::vector<std::shared_ptr<FrameSink>> sinks_of(const std::string& job_id, bool drop);

  mutable std::mutex mutex_;
  std::map<std::string, std::vector<std::weak_ptr<FrameSink>>> sinks_;
};

}  // namespace grainstorm::server
