#pragma once
// Figures of a "grid" study (thesis fig. 5.26-5.28): the phase label and the Binder
// cumulant G over (Cv, beta), (Cv, kn), (Cv, m) and (Cv, R/d), for each of them the study
// varies.

#include <string>
#include <vector>

#include "sweep/results/figure.hpp"
#include "sweep/results/results_database.hpp"

namespace sweep::results {

extern const char* const kPhaseMapSql;

/// Two figures (phase label, G) per parameter that varies besides Cv; runs that share
/// (Cv, parameter) but differ elsewhere (seeds, other axes) are pooled: mean G, most
/// frequent phase.
std::vector<Figure> phase_map_figures(const ResultsDatabase& db, const std::string& study);

/// The query behind phase_boundary_figures (?1: the study).
extern const char* const kPhaseBoundarySql;
/// Cv_crit (the `phase_boundary` view) against each other swept axis, with its bracket;
/// phase_map_figures includes them.
std::vector<Figure> phase_boundary_figures(const ResultsDatabase& db, const std::string& study);

}  // namespace sweep::results
