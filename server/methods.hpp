// The JSON-RPC methods of grainstormd (docs/server.md describes each).
#pragma once

#include <functional>
#include <string>

#include "dispatcher.hpp"
#include "job_manager.hpp"
#include "options.hpp"

namespace grainstorm::server {

struct MethodContext {
  JobManager& jobs;
  const Options& options;
  std::string token;  // empty: mutating methods need none
  std::function<std::size_t()> connections;
  std::function<std::size_t()> queued_bytes;
  double started_at = 0.0;
};

void add_methods(Dispatcher& dispatcher, const MethodContext& context);

}  // namespace grainstorm::server
