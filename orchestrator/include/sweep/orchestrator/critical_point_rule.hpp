#pragma once
// When a hysteresis branch has a critical point: the `critical_points` view (the one
// definition, store_views.cpp) applies these; the figures read the view.

namespace sweep::orchestrator {

/// Along a branch (one study, R/d, seed, direction), in the order it visits Cv, the
/// consecutive pair of runs with the largest |dVavg| is a transition when
/// |dVavg| >= kCriticalMinJump (units of U) and
/// |dVavg| >= kCriticalMinSignificance x sqrt(err_1^2 + err_2^2) (standard errors of the
/// two Vavg); the critical point is the pair's midpoint. Else the branch has none.
inline constexpr double kCriticalMinJump = 0.05;
inline constexpr double kCriticalMinSignificance = 3;

}  // namespace sweep::orchestrator
