#pragma once

#include <csignal>

namespace grainstorm::client {

// While alive, the first SIGINT only raises a flag (the run then stops at a step boundary and
// writes what it has); a second SIGINT kills the process as usual.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  bool raised() const;

 private:
  struct sigaction previous_ {};
};

}  // namespace grainstorm::client
