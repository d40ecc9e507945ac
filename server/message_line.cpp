#include "message_line.hpp"

#include <utility>

namespace grainstorm::server {

std::string encode(const nlohmann::json& message) {
  return message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

SharedLine shared_line(std::string text) {
  text += '\n';
  return std::make_shared<const std::string>(std::move(text));
}

}  // namespace grainstorm::server
