#include "frame_hub.hpp"

#include <algorithm>

namespace grainstorm::server {

void FrameHub::subscribe(const std::string& job_id, const std::shared_ptr<FrameSink>& sink) {
  std::lock_guard lock(mutex_);
  sinks_[job_id].push_back(sink);
}

void FrameHub::unsubscribe(const std::string& job_id, const FrameSink* sink) {
  std::lock_guard lock(mutex_);
  const auto it = sinks_.find(job_id);
  if (it == sinks_.end()) return;
  std::erase_if(it->second, [&](const std::weak_ptr<FrameSink>& w) {
    const auto s = w.lock();
    return s == nullptr || s.get() == sink;
  });
  if (it->second.empty()) sinks_.erase(it);
}

std::vector<std::shared_ptr<FrameSink>> FrameHub::sinks_of(const std::string& job_id, bool drop) {
  std::lock_guard lock(mutex_);
  const auto it = sinks_.find(job_id);
  if (it == sinks_.end()) return {};
  std::vector<std::shared_ptr<FrameSink>> live;
  for (const auto& w : it->second) {
    if (auto s = w.lock()) live.push_back(std::move(s));
  }
  if (drop || live.empty()) {
    sinks_.erase(it);
  } else if (live.size() != it->second.size()) {
    it->second.assign(live.begin(), live.end());
  }
  return live;
}

// Sinks are called outside the lock, so one may subscribe or unsubscribe from its callback.
void FrameHub::publish_frame(const std::string& job_id, std::int64_t seq, const SharedLine& line) {
  for (const auto& sink : sinks_of(job_id, false)) sink->on_frame(job_id, seq, line);
}

void FrameHub::publish_state(const std::string& job_id, JobState state, const SharedLine& line) {
  for (const auto& sink : sinks_of(job_id, is_terminal(state))) sink->on_state(job_id, state, line);
}

bool FrameHub::watched(const std::string& job_id) const {
  std::lock_guard lock(mutex_);
  return sinks_.contains(job_id);
}

std::size_t FrameHub::watchers() const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& [id, sinks] : sinks_) n += sinks.size();
  return n;
}

}  // namespace grainstorm::server
