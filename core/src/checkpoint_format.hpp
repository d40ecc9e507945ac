// The checkpoint's envelope (grainstorm/checkpoint.hpp): the header around a body of state.
#pragma once

#include <string>
#include <string_view>

#include "grainstorm/checkpoint.hpp"

namespace grainstorm {

// The header for `info` (version and checksum filled in), then the body.
std::string seal_checkpoint(const CheckpointInfo& info, std::string_view body);
// The body of a checkpoint that inspect_checkpoint() accepted.
std::string_view checkpoint_body(std::string_view checkpoint);

}  // namespace grainstorm
