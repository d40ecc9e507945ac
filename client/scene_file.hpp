#pragma once

#include <string>

#include "grainstorm/scene.hpp"

namespace grainstorm::client {

// Reads and validates a scene file. An invalid scene prints "error: <path>: <reason>" on stderr and
// exits with kExitUsage; an unreadable file throws std::runtime_error.
Scene load_scene(const std::string& file);

}  // namespace grainstorm::client
