#include "sweep/results/critical_point.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace sweep::results {

std::optional<CriticalPoint> locate_critical_point(std::vector<LoopPoint> branch, bool ascending,
                                                   const TransitionRule& rule) {
  branch.erase(std::remove_if(branch.begin(), branch.end(),
                              [](const LoopPoint& p) {
                                return !std::isfinite(p.Cv) || !std::isfinite(p.Vavg);
                              }),
               branch.end());
  std::sort(branch.begin(), branch.end(), [ascending](const LoopPoint& a, const LoopPoint& b) {
    return ascending ? a.Cv < b.Cv : a.Cv > b.Cv;
  });
  if (branch.size() < 2) return std::nullopt;
  std::size_t best = 0;
  double largest = -1;
  for (std::size_t i = 0; i + 1 < branch.size(); ++i) {
    const double jump = std::abs(branch[i + 1].Vavg - branch[i].Vavg);
    if (jump > largest) {
      largest = jump;
      best = i;
    }
  }
  const double error = std::hypot(branch[best].Vavg_err, branch[best + 1].Vavg_err);
  const double significance = error > 0 ? largest / error : std::numeric_limits<double>::infinity();
  if (largest < rule.min_jump || significance < rule.min_significance) return std::nullopt;
  CriticalPoint point;
  point.significance = significance;
  point.Cv_before = branch[best].Cv;
  point.Cv_after = branch[best + 1].Cv;
  point.V_before = branch[best].Vavg;
  point.V_after = branch[best + 1].Vavg;
  point.Cv = 0.5 * (point.Cv_before + point.Cv_after);
  return point;
}

std::string critical_point_method(const TransitionRule& rule) {
  std::ostringstream out;
  out << "On each branch (one R/d, one seed, one direction) the runs are taken in the order "
         "the branch visits Cv; the critical point is the midpoint of the consecutive pair of Cv "
         "with the largest change |dVavg|, and its uncertainty is half their spacing. The change "
         "counts as a transition when it is at least "
      << rule.min_jump << " (in units of U) and at least " << rule.min_significance
      << " combined standard errors of the two Vavg; a branch without one has no critical "
         "point (\"none\").";
  return out.str();
}

}  // namespace sweep::results
