// What an RPC method may ask of the connection that called it.
#pragma once

#include <cstdint>
#include <string>

namespace grainstorm::server {

class Connection {
 public:
  virtual ~Connection() = default;
  // Streams the job's stored frames from `from_seq` on, then live ones, then its terminal state.
  // Called after the job is known to exist; the streaming starts after the response is written.
  virtual void watch(const std::string& job_id, std::int64_t from_seq) = 0;
};

}  // namespace grainstorm::server
