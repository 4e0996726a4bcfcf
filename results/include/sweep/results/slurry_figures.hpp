#pragma once
// Figures of passive-slurry studies (thesis ch. 4): the drum's regime map over (Cv, Fr)
// (fig. 4.1), mean velocity vs depth below the free surface (fig. 4.2c), the incoming
// Froude number vs dam height per Cv (fig. 4.4b) and the normalized free surface vs L* per
// H/h, one figure per Cv (fig. 4.5, 4.6).

#include <optional>
#include <string>
#include <vector>

#include "sweep/orchestrator/config/run_config.hpp"
#include "sweep/results/figure.hpp"
#include "sweep/results/results_database.hpp"
#include "sweep/results/run_figures.hpp"

namespace sweep::results {

/// drum or incline_dam when the study's runs are slurry runs, crowd for a crowd study
/// (and for a database written before slurries existed).
orchestrator::ScenarioKind study_scenario(const ResultsDatabase& db, const std::string& study);

/// Done slurry runs for the per-run figures: those in `requested` (ids or unique prefixes),
/// else for a drum the first run of each regime (by Cv, then Fr; with seeds, the first seed of
/// the first grid point most of whose seeds gave it), for an incline the first,
/// middle and last by (Cv, H/h). Requested runs that are not done runs of the study are
/// listed in `skipped`.
std::vector<ChosenRun> choose_slurry_runs(const ResultsDatabase& db, const std::string& study,
                                          const std::vector<std::string>& requested,
                                          std::vector<std::string>& skipped);

/// Regime of each drum run over (Cv, Fr), coloured and labelled by regime.
std::optional<Figure> drum_regime_map_figure(const ResultsDatabase& db, const std::string& study);
/// delta against Cv, the mean and spread over the seeds, one curve per (Fr, wall spacing,
/// friction); the thesis' 27 mm where the study runs Liao's drum.
std::optional<Figure> drum_delta_figure(const ResultsDatabase& db, const std::string& study);
/// V/V_s vs y/delta, and velocity [m/s] vs depth [m], one curve per run.
std::optional<Figure> depth_profile_figure(const ResultsDatabase& db, const std::string& study,
                                           const std::vector<ChosenRun>& runs);
/// Incoming Froude number vs H/h, one curve per Cv; runs with a dead zone ringed.
std::optional<Figure> dam_froude_figure(const ResultsDatabase& db, const std::string& study);
/// NFS vs L*, one curve per H/h, one figure per Cv (nfs_Cv_<Cv>).
std::vector<Figure> free_surface_figures(const ResultsDatabase& db, const std::string& study);

extern const char* const kDrumRegimeSql;
extern const char* const kDrumDeltaSql;
extern const char* const kDamFroudeSql;

}  // namespace sweep::results
