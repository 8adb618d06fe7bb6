// Typed errors of the engine library. The library throws, the tools turn them into exit codes
// (2 for ConfigError, 3 for SimulationError and anything else).
#pragma once

#include <stdexcept>
#include <string>

namespace gfdr {

// A scene, option or checkpoint that cannot be used; the message names the file, the field,
// the value and the valid range, on one line.
class ConfigError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// The simulation cannot go on (the watchdog's stalled clock); the message names the time, the
// event count and the particles involved.
class SimulationError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

} // namespace gfdr
