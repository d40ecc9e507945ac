// What one connection may cost: the bounds a Session holds each client to (docs/server.md, Limits).
#pragma once

#include <chrono>
#include <cstddef>

namespace grainstorm::server {

struct SessionLimits {
  std::size_t max_line_bytes = 4 << 20;
  // Bytes queued for the client past which frames are not queued (they are dropped and a job.gap
  // announced, or replayed later) and requests are no longer read: what a slow client costs.
  std::size_t stream_buffer_bytes = 1 << 20;
  std::size_t max_watches = 64;
  // A request line must arrive whole within this of its first byte (slow senders).
  std::chrono::seconds request_timeout{30};
  // A connection with no request, no watch and nothing to send is closed after this.
  std::chrono::seconds idle_timeout{300};
  // A write that makes no progress for this long closes the connection (a client that stopped
  // reading).
  std::chrono::seconds write_timeout{120};
};

}  // namespace grainstorm::server
