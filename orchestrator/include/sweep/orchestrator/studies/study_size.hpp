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

/// Most agent-steps a study's runs may cost at their caps (max_time): 1e16 is about six
/// years of one core at 5e7 particle-steps/s; more is a typo (a cap or an arena 1000x too
/// large), not a study.
inline constexpr double kMaxStudyAgentSteps = 1e16;

/// Refuses (ConfigError naming `file`) a study whose runs, at their caps, cost more than
/// kMaxStudyAgentSteps `agent_steps`.
void check_study_cost(double agent_steps, const std::string& file);

}  // namespace sweep::orchestrator
