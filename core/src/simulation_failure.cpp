#include <string>

#include "grainstorm/simulation.hpp"

namespace grainstorm {

namespace {
std::string message(SimulationFailure::Kind kind, std::int64_t step, std::int64_t grain,
                    const std::string& detail) {
  std::string text =
      "simulation failed (" + std::string(to_string(kind)) + ") at step " + std::to_string(step);
  if (grain >= 0) text += ", grain " + std::to_string(grain);
  return text + ": " + detail;
}
}  // namespace

SimulationFailure::SimulationFailure(Kind kind, std::int64_t step, std::int64_t grain,
                                     const std::string& detail)
    : std::runtime_error(message(kind, step, grain, detail)),
      kind_(kind),
      step_(step),
      grain_(grain) {}

const char* to_string(SimulationFailure::Kind kind) {
  switch (kind) {
    case SimulationFailure::Kind::non_finite:
      return "non-finite";
    case SimulationFailure::Kind::overlap:
      return "overlap";
    case SimulationFailure::Kind::escaped:
      return "escaped";
  }
  return "unknown";
}

}  // namespace grainstorm
