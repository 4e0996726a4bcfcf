#pragma once
// Figures of single runs, whatever the study: radial profiles (thesis fig. 5.1, 5.2, 5.7,
// 5.11, 5.12e-f), histograms of v_r and v_theta (fig. 5.6), mean square displacement (fig.
// 5.9) and a snapshot of the final state (fig. 5.1 d-f, 5.2, 5.11).

#include <optional>
#include <string>
#include <vector>

#include "sweep/results/figure.hpp"
#include "sweep/results/results_database.hpp"

namespace sweep::results {

/// A finished run chosen for the per-run figures, with a label that says what it is.
struct ChosenRun {
  std::string run_id;
  std::string label;  ///< e.g. "R/d 6, Cv 0.5, forward, Vavg 0.31 (3d57ccb8)"
  double Vavg = 0;
  /// Sign of the run's mean v_theta (results.rotation_sense): +1 counter-clockwise, -1
  /// clockwise, 0 none or unknown. The histograms flip v_theta by it.
  int rotation_sense = 0;
};

/// The done runs of the study with a radial profile: those in `requested` (run ids or
/// unique prefixes of them) when given, else the most ordered, the median and the least
/// ordered by Vavg. Requested runs that are not done runs of this study are listed in
/// `skipped`.
std::vector<ChosenRun> choose_runs(const ResultsDatabase& db, const std::string& study,
                                   const std::vector<std::string>& requested,
                                   std::vector<std::string>& skipped);

/// v_r, v_theta, |v| (all in units of sqrt(beta R)) and the panic factor vs r/R.
std::optional<Figure> radial_profile_figure(const ResultsDatabase& db, const std::string& study,
                                            const std::vector<ChosenRun>& runs);
/// Probability densities of v_r and of v_theta times the run's rotation sense (a clockwise
/// crowd's histogram mirrored, so that ordered crowds of both senses overlay), each axis
/// fitted to the bins that hold samples.
std::optional<Figure> velocity_histogram_figure(const ResultsDatabase& db, const std::string& study,
                                                const std::vector<ChosenRun>& runs);
/// MSD vs lag, log-log, axes fitted to the curves, with a slope-2 (ballistic) guide through
/// the first run's shortest lag and a slope-1 (diffusive) one through its longest.
std::optional<Figure> msd_figure(const ResultsDatabase& db, const std::string& study,
                                 const std::vector<ChosenRun>& runs);

/// speed: |v| in m/s over the particles' bounding box, for slurry runs (no arena, no U).
enum class SnapshotColour { vtheta, panic, speed };
/// The run's final state: agents as disks coloured by v_theta / U (or by the panic factor,
/// which needs the crowd velocity of each agent, recomputed from the state, or by speed),
/// the wall, and the velocity coarse-grained on a grid as arrows. nullopt when no final
/// state was kept.
std::optional<Figure> snapshot_figure(const ResultsDatabase& db, const ChosenRun& run,
                                      SnapshotColour colour);

}  // namespace sweep::results
