// A finished crowd run: runs, results, the series the output options ask for, its final
// state, its probe outcome.

#include "store_impl.hpp"

namespace sweep::orchestrator {

using store_detail::finite;
using store_detail::kNow;

namespace store_detail {

void record_crowd(SqliteConnection& db, const RunNode& node, const engine::RunResult& result,
                  double wall_s, int threads, const OutputOptions& output, bool keep_final_state,
                  const std::optional<ProbeOutcome>& probe) {
  const std::string& id = node.run_id;
  {
    SqliteStatement q = db.prepare(std::string(R"sql(
      UPDATE runs SET status = 'done', error = NULL, finished = )sql") +
                                   kNow + R"sql(,
        wall_s = ?2, threads = ?3, steps = ?4, sim_time_s = ?5, converged = ?6,
        steady_time_s = ?7 WHERE run_id = ?1)sql");
    q.bind(1, id)
        .bind(2, wall_s)
        .bind(3, threads)
        .bind(4, static_cast<std::int64_t>(result.steps))
        .bind(5, result.measure_end)
        .bind(6, result.converged ? 1 : 0)
        .bind(7, result.steady_time >= 0 ? std::optional(result.steady_time) : std::nullopt);
    q.run();
  }
  {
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
  if (output.samples) {
    SqliteStatement q = db.prepare(
        "INSERT INTO samples (run_id, sample, t_s, V, vr, vtheta, speed, polarization) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    for (std::size_t i = 0; i < result.series.size(); ++i) {
      const engine::Sample& s = result.series[i];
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
  if (output.profiles) {
    const engine::RadialProfile& p = result.profile;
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
  if (output.histograms) {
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
  if (output.msd) {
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
  if (keep_final_state) {
    insert_final_state(db, id, result.final_state);
  }
  if (probe) {
    SqliteStatement q = db.prepare(
        "UPDATE probes SET ordered = ?2, transitioned = ?3, Vavg = ?4 WHERE run_id = ?1");
    q.bind(1, id)
        .bind(2, probe->ordered ? 1 : 0)
        .bind(3, probe->transitioned ? 1 : 0)
        .bind(4, result.Vavg);
    q.run();
  }
  delete_checkpoint(db, id);
}

}  // namespace store_detail

}  // namespace sweep::orchestrator
