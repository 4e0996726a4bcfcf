#pragma once
// The checks behind every validate(): a value outside what is allowed becomes a
// ParameterError that names the parameter, its value and the allowed range.

#include <sstream>
#include <string>

#include "sweep/engine/errors.hpp"
#include "sweep/engine/parameters.hpp"

namespace sweep::engine {

/// A value as messages print it (6 significant digits).
inline std::string format_parameter_value(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

/// Most particles (agents and walls) one arena may hold: 50 GB at the ~500 bytes each that
/// the state, the cell lists and the kernel's copies take. Checked before anything is
/// allocated (or rounded into an int), so 1e12 agents are refused at once, the memory named.
inline constexpr double kMaxParticles = 1e8;
/// Memory one particle takes in a run, about (state, cell lists, kernel tiles).
inline constexpr double kBytesPerParticle = 500;

inline void require(bool ok, const std::string& name, double value, const std::string& allowed) {
  if (!ok) throw ParameterError(name, value, allowed);
}

/// The second clock's range, crowd or slurry: steps between refreshes of v_c.
inline void require_crowd_interval(int steps) {
  require(steps >= 1 && steps <= kMaxCrowdInterval, "crowd_interval", steps,
          "must be an integer in [1, " + std::to_string(kMaxCrowdInterval) + "] steps");
}

}  // namespace sweep::engine
