#pragma once
// The results columns computed from a crowd run's samples (layout 4): see
// store_result_statistics.cpp and docs/model.md "Observables".

#include <optional>
#include <string>
#include <vector>

#include "sweep/engine/observables.hpp"
#include "sweep/orchestrator/store/sqlite_connection.hpp"

namespace sweep::orchestrator::store_detail {

/// A run's window is short when it spans fewer than this many autocorrelation times of V.
inline constexpr double kMinWindowOverTau = 20;
/// Width of the centred mean of V that the time to order reads [s].
inline constexpr double kChangeSmoothing_s = engine::kPhaseSmoothing_s;

struct ResultStatistics {
  std::optional<double> tau_V_s, window_over_tau;
  std::optional<bool> short_window;
  std::optional<double> Vavg_err_tau, G_err, speed_err, vtheta_err, polarization_err;
  std::string transition;  ///< "orders", "disorders" or empty (no change)
  std::optional<double> transition_time_s;
};

/// From every sample of a run (equilibration included) and its results row.
ResultStatistics result_statistics(const std::vector<engine::Sample>& series, double measure_start,
                                   double measure_end, double Vavg, double Vavg_err);
/// Writes them into the run's results row.
void update_result_statistics(SqliteConnection& db, const std::string& run_id,
                              const ResultStatistics& statistics);
/// For every results row with stored samples (the migration to layout 4).
void fill_result_statistics(SqliteConnection& db);

}  // namespace sweep::orchestrator::store_detail
