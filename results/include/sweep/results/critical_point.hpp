#pragma once
// Where a hysteresis branch changes state, as the database's `critical_points` view
// locates it (the one definition; its rule in sweep/orchestrator/critical_point_rule.hpp):
// the largest jump of Vavg between consecutive Cv along the branch, if it is at least
// 0.05 U and 3 combined standard errors, located at the midpoint of the two Cv. Phase
// labels flicker on a small, noisy arena and depend on a threshold of V; the jump needs
// only to stand out of the noise.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sweep/results/results_database.hpp"

namespace sweep::results {

struct CriticalPoint {
  double Cv = 0;         ///< midpoint of the bracketing pair
  double Cv_before = 0;  ///< the pair, in the order the branch visits them
  double Cv_after = 0;
  double V_before = 0, V_after = 0;
  double significance = 0;  ///< |jump| / sqrt(err_before^2 + err_after^2); inf if no errors
  double jump() const { return V_after - V_before; }  ///< > 0: order appears, < 0: it is lost
  double width() const;                               ///< |Cv_after - Cv_before|
};

/// Critical points of one R/d and seed, from its forward and backward branches.
struct SizeCriticalPoints {
  double R_over_d = 0;
  std::int64_t seed = 0;
  std::optional<CriticalPoint> forward, backward;
  std::optional<double> mean() const;
};

/// The query behind read_critical_points (?1: the study).
extern const char* const kCriticalPointSql;
/// The `critical_points` view's rows of `study`, one per R/d and seed.
std::vector<SizeCriticalPoints> read_critical_points(const ResultsDatabase& db,
                                                     const std::string& study);

/// How the view locates critical points, for the README of the figures.
std::string critical_point_method();

}  // namespace sweep::results
