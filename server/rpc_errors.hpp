// The one place where the job layer's errors become JSON-RPC errors (docs/server.md lists them).
#pragma once

#include "grainstorm/protocol/rpc.hpp"
#include "job_error.hpp"

namespace grainstorm::server {

// The code, message and data a client sees for `error`. Paths are JSON pointers into params: the
// scene's under /scene, the job's id at /id.
protocol::rpc::Error rpc_error(const JobError& error);

}  // namespace grainstorm::server
