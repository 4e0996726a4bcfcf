#pragma once
// Figures of an "impulse_bisection" study (thesis fig. 5.13): the final Vavg of every probe
// vs the kicked fraction, per mode, and the critical fraction vs the impulse magnitude u,
// per mode, forward and backward.

#include <string>
#include <vector>

#include "sweep/results/figure.hpp"
#include "sweep/results/results_database.hpp"

namespace sweep::results {

extern const char* const kImpulseProbeSql;
extern const char* const kImpulseThresholdSql;

/// One "final V vs fraction" figure per direction with probes, then "critical fraction vs
/// u" (with a README table of the thresholds in its notes).
std::vector<Figure> impulse_figures(const ResultsDatabase& db, const std::string& study);

}  // namespace sweep::results
