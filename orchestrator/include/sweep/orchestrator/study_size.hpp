#pragma once
// The cost cap on a study file's expansion, checked from the sizes of its lists before
// any run is made.

#include <string>

namespace sweep::orchestrator {

/// Most runs a study file may expand to: a typo in a value list is refused at once instead
/// of spinning through 1e10 configs.
inline constexpr double kMaxStudyRuns = 100000;

/// Refuses (ConfigError at `json_path`) a study of more than kMaxStudyRuns `runs`, said as
/// `how` ("3 seeds x 2 R_over_d x 1000000 Cv"); `runs` is a double so products of list
/// sizes cannot overflow.
void check_study_runs(double runs, const std::string& how, const std::string& file,
                      const std::string& json_path);

}  // namespace sweep::orchestrator
