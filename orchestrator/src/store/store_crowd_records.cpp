// A finished crowd run: runs, results, the series the output options ask for, its final
// state, its probe outcome.

#include "store_impl.hpp"
#include "store_result_statistics.hpp"

namespace sweep::orchestrator {

using store_detail::finite;
using store_detail::kNow;

namespace store_detail {

namespace {

void mark_done(SqliteConnection& db, const FinishedRun& run, const engine::RunResult& result) {
  SqliteStatement q = db.prepare(std::string(R"sql(
    UPDATE runs SET status = 'done', error = NULL, finished = )sql") +
                                 kNow + R"sql(,
      wall_s = ?2, threads = ?3, steps = ?4, sim_time_s = ?5, converged = ?6,
      steady_time_s = ?7 WHERE run_id = ?1)sql");
  q.bind(1, run.node.run_id)
      .bind(2, run.wall_s)
      .bind(3, run.threads)
      .bind(4, static_cast<std::int64_t>(result.steps))
      .bind(5, result.measure_end)
      .bind(6, result.converged ? 1 : 0)
      .bind(7, result.steady_time >= 0 ? std::optional(result.steady_time) : std::nullopt);
  q.run();
}

void insert_results(SqliteConnection& db, const std::string& id, const engine::RunResult& result) {
  SqliteStatement q = db.prepare(R"sql(
    INSERT INTO results (run_id, Vavg, Vavg_err, G, speed, vtheta, polarization,
      rotation_sense, phase, converged, steady_time_s, measure_start_s, measure_end_s,
      hist_vr_outside, hist_vtheta_outside)
    VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15))sql");
  q.bind(1, id)
      .bind(2, finite(result.Vavg))
      .bind(3, finite(result.Vavg_err))
      .bind(4, finite(result.G))
      .bind(5, finite(result.speed))
      .bind(6, finite(result.vtheta))
      .bind(7, finite(result.polarization))
      .bind(8, result.rotation_sense)
      .bind(9, engine::phase_name(result.phase))
      .bind(10, result.converged ? 1 : 0)
      .bind(11, result.steady_time >= 0 ? std::optional(result.steady_time) : std::nullopt)
      .bind(12, result.measure_start)
      .bind(13, result.measure_end)
      .bind(14, result.hist_vr.outside)
      .bind(15, result.hist_vtheta.outside);
  q.run();
}

void insert_samples(SqliteConnection& db, const std::string& id,
                    const std::vector<engine::Sample>& series) {
  SqliteStatement q = db.prepare(
      "INSERT INTO samples (run_id, sample, t_s, V, vr, vtheta, speed, polarization) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  for (std::size_t i = 0; i < series.size(); ++i) {
    const engine::Sample& s = series[i];
    q.bind(1, id)
        .bind(2, static_cast<std::int64_t>(i))
        .bind(3, s.t)
        .bind(4, s.V)
        .bind(5, s.vr)
        .bind(6, s.vtheta)
        .bind(7, s.speed)
        .bind(8, s.polarization);
    q.run();
  }
}

void insert_profile(SqliteConnection& db, const std::string& id, const engine::RadialProfile& p) {
  SqliteStatement q = db.prepare(
      "INSERT INTO profiles (run_id, bin, r_over_R, vr, vtheta, speed, density, panic) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  const auto at = [](const std::vector<double>& xs, std::size_t i) {
    return i < xs.size() ? std::optional(xs[i]) : std::nullopt;
  };
  for (std::size_t i = 0; i < p.r_over_R.size(); ++i) {
    q.bind(1, id)
        .bind(2, static_cast<std::int64_t>(i))
        .bind(3, p.r_over_R[i])
        .bind(4, at(p.vr, i))
        .bind(5, at(p.vtheta, i))
        .bind(6, at(p.speed, i))
        .bind(7, at(p.density, i))
        .bind(8, at(p.panic, i));
    q.run();
  }
}

void insert_histograms(SqliteConnection& db, const std::string& id,
                       const engine::RunResult& result) {
  SqliteStatement q = db.prepare(
      "INSERT INTO histograms (run_id, component, bin, centre, density) "
      "VALUES (?1, ?2, ?3, ?4, ?5)");
  for (const auto& [name, h] :
       {std::pair<const char*, const engine::Histogram*>{"vr", &result.hist_vr},
        {"vtheta", &result.hist_vtheta}}) {
    for (std::size_t k = 0; k < h->density.size(); ++k) {
      q.bind(1, id)
          .bind(2, name)
          .bind(3, static_cast<std::int64_t>(k))
          .bind(4, h->bin_centre(k))
          .bind(5, h->density[k]);
      q.run();
    }
  }
}

void insert_msd(SqliteConnection& db, const std::string& id, const engine::RunResult& result) {
  SqliteStatement q =
      db.prepare("INSERT INTO msd (run_id, point, lag_s, msd_m2) VALUES (?1, ?2, ?3, ?4)");
  for (std::size_t i = 0; i < result.msd.lag.size() && i < result.msd.msd.size(); ++i) {
    q.bind(1, id)
        .bind(2, static_cast<std::int64_t>(i))
        .bind(3, result.msd.lag[i])
        .bind(4, result.msd.msd[i]);
    q.run();
  }
}

void update_probe(SqliteConnection& db, const std::string& id, const ProbeOutcome& probe,
                  double Vavg) {
  SqliteStatement q =
      db.prepare("UPDATE probes SET ordered = ?2, transitioned = ?3, Vavg = ?4 WHERE run_id = ?1");
  q.bind(1, id).bind(2, probe.ordered ? 1 : 0).bind(3, probe.transitioned ? 1 : 0).bind(4, Vavg);
  q.run();
}

}  // namespace

void record_crowd(SqliteConnection& db, const FinishedRun& run, const engine::RunResult& result) {
  const std::string& id = run.node.run_id;
  mark_done(db, run, result);
  insert_results(db, id, result);
  update_result_statistics(db, id,
                           result_statistics(result.series, result.measure_start,
                                             result.measure_end, result.Vavg, result.Vavg_err));
  if (run.output.samples) insert_samples(db, id, result.series);
  if (run.output.profiles) insert_profile(db, id, result.profile);
  if (run.output.histograms) insert_histograms(db, id, result);
  if (run.output.msd) insert_msd(db, id, result);
  if (run.keep_final_state) insert_final_state(db, id, result.final_state);
  if (run.probe) update_probe(db, id, *run.probe, result.Vavg);
  delete_checkpoint(db, id);
}

}  // namespace store_detail

}  // namespace sweep::orchestrator
