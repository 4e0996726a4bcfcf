#pragma once
// Critical points over seeds (the `critical_point_ensembles` and `loop_widths` views),
// their power laws weighted by the seeds' standard errors, and the time to order (the
// `ordering_times` view): docs/database.md "Ensembles".

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "sweep/results/figure.hpp"
#include "sweep/results/power_law_fit.hpp"
#include "sweep/results/results_database.hpp"

namespace sweep::results {

/// One row of critical_point_ensembles: one R/d, direction and rule over the seeds.
struct EnsemblePoint {
  double R_over_d = 0;
  std::string direction, rule;
  std::size_t seeds = 0, seeds_with_point = 0;
  double mean = NAN, se = NAN, min = NAN, max = NAN;  ///< NaN: no point (se: fewer than 2)
  double resolution = NAN;  ///< mean of the seeds' own errors (Cv_crit_err_mean)
};
extern const char* const kEnsembleSql;  ///< ?1: the study
std::vector<EnsemblePoint> read_critical_point_ensembles(const ResultsDatabase& db,
                                                         const std::string& study);

/// The power law of one direction and rule's mean Cv_crit vs R/d, weighted by the standard
/// errors over seeds when every size with a point has 2 or more seeds with one (an SE of 0,
/// every seed in the same bracket, is floored at resolution / sqrt(n)); else unweighted.
/// `note` says which and how good (describe_fit), or why there is none.
struct EnsembleFit {
  std::string direction, rule;
  std::optional<PowerLawFit> fit;
  std::string note;
};
EnsembleFit fit_ensemble(const std::vector<EnsemblePoint>& points, const std::string& direction,
                         const std::string& rule);

/// Mean Cv_crit +- its standard error over seeds vs R/d, forward and backward, for one rule,
/// with the fitted power laws; nullopt when no branch of that rule has a point.
std::optional<Figure> ensemble_critical_point_figure(const std::vector<EnsemblePoint>& points,
                                                     const std::string& study,
                                                     const std::string& rule);

extern const char* const kLoopWidthSql;  ///< ?1: the study
/// Loop width (forward - backward Cv_crit of a seed) +- its standard error vs R/d per rule.
std::optional<Figure> loop_width_figure(const ResultsDatabase& db, const std::string& study);

extern const char* const kOrderingTimeSql;  ///< ?1: the study
/// Mean time to change state (forward: to order; backward: to disorder) +- its standard
/// error over seeds vs Cv, one curve per R/d and direction.
std::optional<Figure> ordering_time_figure(const ResultsDatabase& db, const std::string& study);

}  // namespace sweep::results
