#pragma once
// Where a hysteresis branch changes state: the largest jump of Vavg between consecutive
// Cv along the branch, located at the midpoint of the two Cv. Phase labels flicker on a
// small, noisy arena and depend on a threshold of V; the jump needs only to stand out of
// the noise (its size in combined standard errors).

#include <optional>
#include <string>
#include <vector>

namespace sweep::results {

struct LoopPoint {
  double Cv = 0;
  double Vavg = 0;
  double Vavg_err = 0;  ///< standard error of Vavg (0: unknown)
};

/// When the largest jump counts as a transition.
struct TransitionRule {
  double min_jump = 0.05;       ///< |dVavg| at least this (units of U)
  double min_significance = 3;  ///< and at least this many combined standard errors
};

struct CriticalPoint {
  double Cv = 0;         ///< midpoint of the bracketing pair
  double Cv_before = 0;  ///< the pair, in the order the branch visits them
  double Cv_after = 0;
  double V_before = 0, V_after = 0;
  double significance = 0;  ///< |jump| / sqrt(err_before^2 + err_after^2); inf if no errors
  double jump() const { return V_after - V_before; }  ///< > 0: order appears, < 0: it is lost
};

/// The largest |dVavg| between neighbours in Cv (points are sorted by Cv; `ascending`
/// tells the branch's direction, so that before/after follow it). nullopt with fewer than
/// two points or when the largest jump fails `rule` (no transition on the branch).
std::optional<CriticalPoint> locate_critical_point(std::vector<LoopPoint> branch, bool ascending,
                                                   const TransitionRule& rule = {});

/// How locate_critical_point works, for the README of the figures.
std::string critical_point_method(const TransitionRule& rule = {});

}  // namespace sweep::results
