#pragma once
// When a hysteresis branch has a critical point, by two rules: the jump rule (the
// `critical_points` view, store_views.cpp) and the half-height rule (the
// `transition_points` view, store_ensemble_views.cpp, beside the jump rule's rows). The
// views are the definitions; refinement mirrors them here. Which applies when:
// docs/database.md "Critical points".

#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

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

/// Which rule a refinement bisects toward ("refine": {"rule": ...}).
enum class TransitionRule { jump, half_height };

/// One run of a branch, in the order the branch visits Cv.
struct BranchPoint {
  double Cv = 0, V = 0, err = 0;
};

/// The half-height rule: the branch's rotary plateau is its largest Vavg (the first on ties),
/// and the branch changes state when plateau - smallest Vavg passes the jump thresholds
/// above. The point is where Vavg crosses level = plateau / 2, interpolated linearly within
/// the first consecutive pair (in visit order) that crosses it the branch's way: rising
/// (V_before < level <= V_after; the forward branch) or falling (V_before >= level >
/// V_after; the backward branch). Its error propagates the two Vavg errors and half the
/// plateau's: |dCv / dV| sqrt((1 - x)^2 err_before^2 + x^2 err_after^2 + plateau_err^2 / 4),
/// x = (level - V_before) / (V_after - V_before).
struct HalfHeightCrossing {
  std::size_t after = 0;  ///< the pair is (after - 1, after) of the visit
  double Cv = 0, error = 0, level = 0;
};
inline std::optional<HalfHeightCrossing> half_height_crossing(const std::vector<BranchPoint>& visit,
                                                              bool rising) {
  if (visit.size() < 2) return std::nullopt;
  std::size_t top = 0, bottom = 0;
  for (std::size_t k = 1; k < visit.size(); ++k) {
    if (visit[k].V > visit[top].V) top = k;
    if (visit[k].V < visit[bottom].V) bottom = k;
  }
  const double change = visit[top].V - visit[bottom].V;
  if (!(change >= kCriticalMinJump) ||
      change * change <
          kCriticalMinSignificance * kCriticalMinSignificance *
              (visit[top].err * visit[top].err + visit[bottom].err * visit[bottom].err))
    return std::nullopt;
  const double level = visit[top].V / 2;
  for (std::size_t k = 1; k < visit.size(); ++k) {
    const BranchPoint& a = visit[k - 1];
    const BranchPoint& b = visit[k];
    const bool crosses = rising ? a.V < level && b.V >= level : a.V >= level && b.V < level;
    if (!crosses) continue;
    const double x = (level - a.V) / (b.V - a.V);
    const double slope = std::abs(b.Cv - a.Cv) / std::abs(b.V - a.V);
    const double e = visit[top].err;
    return HalfHeightCrossing{
        k, a.Cv + x * (b.Cv - a.Cv),
        slope * std::sqrt((1 - x) * (1 - x) * a.err * a.err + x * x * b.err * b.err + e * e / 4),
        level};
  }
  return std::nullopt;
}

}  // namespace sweep::orchestrator
