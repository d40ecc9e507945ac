// The checkpoint's envelope (grainstorm/checkpoint.hpp): the header around a body of state.
#pragma once

#include <string>
#include <string_view>

#include "grainstorm/checkpoint.hpp"

namespace grainstorm {

// Fills in the header of `checkpoint`, whose first kCheckpointHeaderBytes the body's writer left
// for it (StateWriter(kCheckpointHeaderBytes)): `info`, the version, the body's length and
// checksum.
void seal_checkpoint(const CheckpointInfo& info, std::string& checkpoint);
// The body of a checkpoint that inspect_checkpoint() accepted.
std::string_view checkpoint_body(std::string_view checkpoint);

}  // namespace grainstorm
