// The results columns of layout 4 (docs/model.md "Observables", "Errors and time to order"):
// autocorrelation time of V, errors of G and of the means from the samples'
// autocorrelation, the short-window flag and the time a run changes state. One computation
// from a run's samples, used when a run is recorded and by the migration that fills them
// in for the runs of an older database from their stored samples.

#include "store_result_statistics.hpp"

#include "sweep/engine/observables.hpp"
#include "sweep/orchestrator/studies/critical_point_rule.hpp"

namespace sweep::orchestrator::store_detail {

ResultStatistics result_statistics(const std::vector<engine::Sample>& series, double measure_start,
                                   double measure_end, double Vavg, double Vavg_err) {
  ResultStatistics out;
  std::vector<double> t, V, window_t, window_V, speed, vtheta, polarization;
  for (const engine::Sample& s : series) {
    t.push_back(s.t);
    V.push_back(s.V);
    // The measurement window, as the engine's: the samples after its start, to its end.
    if (s.t > measure_start && s.t <= measure_end) {
      window_t.push_back(s.t);
      window_V.push_back(s.V);
      speed.push_back(s.speed);
      vtheta.push_back(s.vtheta);
      polarization.push_back(s.polarization);
    }
  }
  if (window_V.size() >= 2) {
    const engine::CorrelatedMean v = engine::correlated_mean(window_V);
    const double interval =
        (window_t.back() - window_t.front()) / static_cast<double>(window_t.size() - 1);
    out.tau_V_s = v.autocorrelation.tau * interval;
    out.window_over_tau = (measure_end - measure_start) / *out.tau_V_s;
    out.short_window = !v.autocorrelation.window_found || *out.window_over_tau < kMinWindowOverTau;
    out.Vavg_err_tau = v.error;
    out.G_err = engine::binder_with_error(window_V).error;
    out.speed_err = engine::correlated_mean(speed).error;
    out.vtheta_err = engine::correlated_mean(vtheta).error;
    out.polarization_err = engine::correlated_mean(polarization).error;
  }
  if (const std::optional<engine::StateChange> change = engine::state_change(
          t, V, Vavg, Vavg_err, kCriticalMinJump, kCriticalMinSignificance, kChangeSmoothing_s)) {
    out.transition = change->orders ? "orders" : "disorders";
    out.transition_time_s = change->time;
  }
  return out;
}

void update_result_statistics(SqliteConnection& db, const std::string& run_id,
                              const ResultStatistics& s) {
  SqliteStatement q = db.prepare(R"sql(
    UPDATE results SET tau_V_s = ?2, window_over_tau = ?3, short_window = ?4,
      Vavg_err_tau = ?5, G_err = ?6, speed_err = ?7, vtheta_err = ?8, polarization_err = ?9,
      transition = ?10, transition_time_s = ?11
    WHERE run_id = ?1)sql");
  q.bind(1, run_id)
      .bind(2, s.tau_V_s)
      .bind(3, s.window_over_tau)
      .bind(5, s.Vavg_err_tau)
      .bind(6, s.G_err)
      .bind(7, s.speed_err)
      .bind(8, s.vtheta_err)
      .bind(9, s.polarization_err)
      .bind(11, s.transition_time_s);
  if (s.short_window)
    q.bind(4, *s.short_window ? 1 : 0);
  else
    q.bind_null(4);
  q.bind_or_null(10, s.transition);
  q.run();
}

void fill_result_statistics(SqliteConnection& db) {
  struct Row {
    std::string run_id;
    double start, end, Vavg, Vavg_err;
  };
  std::vector<Row> rows;
  {
    SqliteStatement q = db.prepare(
        "SELECT run_id, measure_start_s, measure_end_s, Vavg, COALESCE(Vavg_err, 0) FROM results "
        "WHERE measure_start_s IS NOT NULL AND measure_end_s IS NOT NULL AND Vavg IS NOT NULL");
    while (q.step())
      rows.push_back({q.column_text(0), q.column_double(1), q.column_double(2), q.column_double(3),
                      q.column_double(4)});
  }
  SqliteStatement samples = db.prepare(
      "SELECT t_s, V, vtheta, speed, polarization FROM samples WHERE run_id = ?1 ORDER BY sample");
  for (const Row& row : rows) {
    std::vector<engine::Sample> series;
    samples.reset();
    samples.bind(1, row.run_id);
    while (samples.step()) {
      engine::Sample s;
      s.t = samples.column_double(0);
      s.V = samples.column_double(1);
      s.vtheta = samples.column_double(2);
      s.speed = samples.column_double(3);
      s.polarization = samples.column_double(4);
      series.push_back(s);
    }
    if (series.empty()) continue;  // no stored samples: the columns stay NULL
    update_result_statistics(db, row.run_id,
                             result_statistics(series, row.start, row.end, row.Vavg, row.Vavg_err));
  }
}

}  // namespace sweep::orchestrator::store_detail
