#include "job_store.hpp"

#include <spdlog/spdlog.h>

namespace grainstorm::server {

void CommitWatch::committed() {
  {
    std::lock_guard lock(mutex_);
    if (!health_.writable) spdlog::info("the store takes writes again");
    health_.writable = true;
    health_.error.clear();
    ++commits_;
  }
  committed_.notify_all();
}

StoreUnwritable CommitWatch::refused(const std::string& why) {
  std::lock_guard lock(mutex_);
  if (health_.writable) {
    spdlog::error("the store takes no writes ({}): jobs wait, submits are refused", why);
    health_.since = unix_now();
  }
  health_.writable = false;
  health_.error = why;
  return StoreUnwritable(why);
}

void CommitWatch::set_check(std::string check) {
  std::lock_guard lock(mutex_);
  health_.check = std::move(check);
}

StoreHealth CommitWatch::health() const {
  std::lock_guard lock(mutex_);
  return health_;
}

void CommitWatch::wait_for_commit(std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  const std::uint64_t seen = commits_;
  committed_.wait_for(lock, timeout, [&] { return commits_ != seen; });
}

}  // namespace grainstorm::server
