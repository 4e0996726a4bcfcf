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

/// The rule for one pair (Vavg and standard error before and after), as the view applies it;
/// adaptive refinement (branch_refinement.hpp) uses it to decide what to bisect.
inline bool is_critical_jump(double V_before, double err_before, double V_after, double err_after) {
  const double jump = V_after - V_before;
  return (jump >= kCriticalMinJump || -jump >= kCriticalMinJump) &&
         jump * jump >= kCriticalMinSignificance * kCriticalMinSignificance *
                            (err_before * err_before + err_after * err_after);
}

}  // namespace sweep::orchestrator
