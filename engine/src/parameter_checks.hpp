#pragma once
// The checks behind every validate(): a value outside what is allowed becomes a
// ParameterError that names the parameter, its value and the allowed range.

#include <sstream>
#include <string>

#include "sweep/engine/parameters.hpp"

namespace sweep::engine {

/// A value as messages print it (6 significant digits).
inline std::string format_value(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

inline void require(bool ok, const std::string& name, double value, const std::string& allowed) {
  if (!ok) throw ParameterError(name, value, allowed);
}

}  // namespace sweep::engine
