// What the HTTP port may cost (docs/server.md, HTTP): the counterpart of SessionLimits.
#pragma once

#include <chrono>
#include <cstddef>

namespace grainstorm::server {

struct HttpLimits {
  std::size_t max_connections = 64;
  std::size_t max_event_streams = 32;  // of those, SSE streams at most
  std::size_t max_header_bytes = 8 * 1024;
  // A request must arrive whole within this of the connection going idle (a kept-alive
  // connection that sends nothing is closed after it).
  std::chrono::seconds request_timeout{30};
  // A write that makes no progress for this long closes the connection.
  std::chrono::seconds write_timeout{120};
  // An event stream with nothing to send writes a comment this often, so that a client that went
  // away is noticed and proxies keep the stream open.
  std::chrono::seconds keep_alive{15};
  std::size_t stream_buffer_bytes = 1
                                    << 20;  // each event stream's outbox, as --stream-buffer-bytes
};

}  // namespace grainstorm::server
