// Base64 (RFC 4648, with padding): binary file chunks in JSON-RPC answers (job.trajectory).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace grainstorm::protocol {

std::string base64_encode(std::string_view bytes);
// None for text that is not padded base64.
std::optional<std::string> base64_decode(std::string_view text);

}  // namespace grainstorm::protocol
