// Numbers in diagnostics, to four significant digits.
#pragma once

#include <sstream>
#include <string>

namespace grainstorm {

inline std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

}  // namespace grainstorm
