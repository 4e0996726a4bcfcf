#pragma once
// How numbers and durations read in labels, messages and the progress display: one place,
// so a value reads the same wherever the orchestrator prints it.

#include <string>

namespace sweep::orchestrator {

/// `x` printed with up to 12 significant digits, as a user would write it ("0.31").
std::string format_value(double x);

/// `x` with 2 significant digits, for costs and rates ("1.1e+11").
std::string format_scientific(double x);

/// "45s", "3m05s", "2h10m".
std::string format_duration(double seconds);

}  // namespace sweep::orchestrator
