#pragma once
// Figures of a "hysteresis" study (thesis fig. 5.3-5.5): the loops Vavg(Cv), the Binder
// cumulant G(Cv), and the critical points vs R/d with their power-law fit.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sweep/results/critical_point.hpp"
#include "sweep/results/figure.hpp"
#include "sweep/results/power_law_fit.hpp"
#include "sweep/results/results_database.hpp"

namespace sweep::results {

struct LoopRun {
  double Cv = 0, Vavg = 0, Vavg_err = 0, G = 0;
  bool converged = false;
  std::string phase, run_id;
  double G_err = 0;           ///< from the samples' autocorrelation (0 when unknown)
  bool short_window = false;  ///< window < 20 autocorrelation times of V
};

/// The runs of one R/d, one seed and one direction, in the order the sweep visited them.
struct LoopBranch {
  double R_over_d = 0;
  std::int64_t seed = 0;
  std::string direction;  ///< "forward" (ascending Cv) or "backward" (descending)
  std::vector<LoopRun> runs;
};

/// The query behind the loop figures (?1: the study).
extern const char* const kHysteresisLoopSql;
std::vector<LoopBranch> read_loop_branches(const ResultsDatabase& db, const std::string& study);

struct CriticalPointAnalysis {
  std::vector<SizeCriticalPoints> sizes;
  std::optional<PowerLawFit> forward_fit, backward_fit, mean_fit;  ///< Cv_crit vs R/d
};
/// Power laws of Cv_crit vs R/d through the critical points of each size.
CriticalPointAnalysis analyse_critical_points(std::vector<SizeCriticalPoints> sizes);
/// The same for the `critical_points` view's rows of `study`.
CriticalPointAnalysis analyse_critical_points(const ResultsDatabase& db, const std::string& study);

/// Vavg vs Cv with error bars, one forward and one backward curve per R/d (and seed).
std::optional<Figure> hysteresis_loop_figure(const std::vector<LoopBranch>& branches,
                                             const std::string& study);
/// G vs Cv per R/d with the 1/3 (disordered) and 2/3 (ordered) lines.
std::optional<Figure> binder_cumulant_figure(const std::vector<LoopBranch>& branches,
                                             const std::string& study);
/// Cv_crit forward, backward and mean vs R/d on log-log axes with the fitted power laws.
std::optional<Figure> critical_point_figure(const CriticalPointAnalysis& analysis,
                                            const std::string& study);

}  // namespace sweep::results
