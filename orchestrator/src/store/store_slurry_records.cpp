// Slurry runs: the scenario row at registration (slurry_runs), and a finished run
// (slurry_results, depth or free-surface profile, slurry_samples, its final state).

#include "store_impl.hpp"
#include "sweep/orchestrator/config/run_config.hpp"

namespace sweep::orchestrator {

using store_detail::finite;
using store_detail::kNow;

namespace store_detail {

void insert_slurry_run(SqliteConnection& db, const RunNode& node) {
  // Columns of the other scenario stay NULL.
  SqliteStatement q = db.prepare(R"sql(
    INSERT OR IGNORE INTO slurry_runs (run_id, scenario, D, fill, packing, rpm, Fr, omega,
      angle_deg, flow_height, release_length, run_length, H_over_h, dam_height, dam_position,
      runout_length, wall_spacing, seed, equilibration_time_s, measurement_time_s,
      scenario_json)
    VALUES (:run_id, :scenario, :D, :fill, :packing, :rpm, :Fr, :omega, :angle_deg,
      :flow_height, :release_length, :run_length, :H_over_h, :dam_height, :dam_position,
      :runout_length, :wall_spacing, :seed, :equilibration_time_s, :measurement_time_s,
      :scenario_json))sql");
  const SlurryConfig& slurry = *node.config.slurry();
  const engine::ModelParams& model = node.config.sim.model;
  const nlohmann::json canonical = canonical_json(node.config);
  q.bind(":run_id", node.run_id).bind(":scenario", engine::scenario_name(slurry.scenario));
  if (const auto* drum = std::get_if<engine::DrumParams>(&slurry.scenario)) {
    // Speed both ways, the one the config gave exactly (queries match it) and the other
    // resolved: maps read Fr, people rpm.
    const double omega = drum->omega(model);
    const double g = std::hypot(model.gx, model.gy);
    const std::optional<double> Fr = drum->Fr > 0 ? std::optional(drum->Fr)
                                     : g > 0      ? std::optional(omega * omega * drum->D / 2 / g)
                                                  : std::nullopt;
    q.bind(":D", drum->D)
        .bind(":fill", drum->fill)
        .bind(":packing", drum->packing)
        .bind(":rpm", drum->rpm > 0 ? drum->rpm : omega * 60 / (2 * M_PI))
        .bind(":Fr", Fr)
        .bind(":omega", omega)
        .bind(":wall_spacing",
              drum->wall_spacing > 0 ? drum->wall_spacing : engine::slurry_wall_spacing(model))
        .bind(":seed", static_cast<std::int64_t>(drum->seed));
  } else {
    const auto& dam = std::get<engine::InclineDamParams>(slurry.scenario);
    q.bind(":angle_deg", dam.angle_deg)
        .bind(":flow_height", dam.flow_height)
        .bind(":release_length", dam.release_length)
        .bind(":run_length", dam.run_length)
        .bind(":H_over_h", dam.H_over_h)
        .bind(":dam_height", dam.dam_height())
        .bind(":dam_position", dam.dam_position())
        .bind(":runout_length", dam.runout_length)
        .bind(":wall_spacing",
              dam.wall_spacing > 0 ? dam.wall_spacing : engine::slurry_wall_spacing(model))
        .bind(":seed", static_cast<std::int64_t>(dam.seed));
  }
  // A drum's windows are in turns: the shortest equilibration and the window in seconds.
  const bool drum = std::holds_alternative<engine::DrumParams>(slurry.scenario);
  const double turn =
      drum ? 2 * M_PI / std::abs(std::get<engine::DrumParams>(slurry.scenario).omega(model)) : 0.0;
  q.bind(":equilibration_time_s",
         drum ? slurry.control.steady.min_turns * turn : slurry.control.equilibration_time)
      .bind(":measurement_time_s",
            drum ? slurry.control.measurement_turns * turn : slurry.control.measurement_time)
      .bind(":scenario_json", canonical.at("scenario").dump());
  q.run();
}

void record_slurry(SqliteConnection& db, const FinishedRun& run, const engine::SlurryResult& result,
                   bool drum) {
  const std::string& id = run.node.run_id;
  const double wall_s = run.wall_s;
  const int threads = run.threads;
  const OutputOptions& output = run.output;
  const bool keep_final_state = run.keep_final_state;
  {
    // N: the grains the scenario really built (the incline's is estimated at registration).
    SqliteStatement q = db.prepare(std::string(R"sql(
      UPDATE runs SET status = 'done', error = NULL, finished = )sql") +
                                   kNow + R"sql(,
        wall_s = ?2, threads = ?3, steps = ?4, sim_time_s = ?5, converged = ?7, N = ?6,
        steady_time_s = ?8
        WHERE run_id = ?1)sql");
    q.bind(1, id)
        .bind(2, wall_s)
        .bind(3, threads)
        .bind(4, static_cast<std::int64_t>(result.steps))
        .bind(5, result.final_state.time)
        .bind(6, result.grains)
        .bind(7, result.converged ? 1 : 0)
        .bind(8, result.steady_time >= 0 ? finite(result.steady_time) : std::nullopt);
    q.run();
  }
  {
    SqliteStatement q = db.prepare(R"sql(
      INSERT INTO slurry_results (run_id, scenario, grains, steps, omega, Fr, regime,
        wall_follow, airborne, coverage, bed_angle, surface_speed, V_s, fluidized_depth,
        incoming_height, incoming_speed, froude, dead_zone, dead_zone_length)
      VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18,
        ?19))sql");
    const engine::DrumMetrics& m = result.drum_metrics;
    const engine::FreeSurfaceProfile& f = result.surface;
    const auto if_drum = [&](double x) { return drum ? finite(x) : std::nullopt; };
    const auto if_dam = [&](double x) { return drum ? std::nullopt : finite(x); };
    q.bind(1, id)
        .bind(2, result.scenario)
        .bind(3, result.grains)
        .bind(4, static_cast<std::int64_t>(result.steps))
        .bind(5, if_drum(result.omega))
        .bind(6, finite(result.Fr))
        .bind_or_null(7, drum ? engine::regime_name(result.regime) : std::string())
        .bind(8, if_drum(m.wall_follow))
        .bind(9, if_drum(m.airborne))
        .bind(10, if_drum(m.coverage))
        .bind(11, if_drum(m.bed_angle))
        .bind(12, if_drum(m.surface_speed))
        .bind(13, if_drum(result.depth.surface_velocity))
        .bind(14, if_drum(result.depth.fluidized_depth))
        .bind(15, if_dam(f.incoming_height))
        .bind(16, if_dam(f.incoming_speed))
        .bind(17, if_dam(f.froude))
        .bind(18, drum ? std::optional<double>() : std::optional<double>(f.dead_zone ? 1 : 0))
        .bind(19, if_dam(f.dead_zone_length));
    q.run();
  }
  if (drum) {
    SqliteStatement q = db.prepare(R"sql(
      INSERT INTO drum_measures (run_id, V_s, V_s_err, fluidized_depth, fluidized_depth_err,
        blocks, delta_blocks, converged, steady_time_s, measure_start_s, measure_end_s,
        turns_measured)
      VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12))sql");
    const engine::DepthProfile& p = result.depth;
    const double turns =
        (result.measure_end - result.measure_start) * std::abs(result.omega) / (2 * M_PI);
    q.bind(1, id)
        .bind(2, finite(p.surface_velocity))
        .bind(3, finite(p.surface_velocity_err))
        .bind(4, finite(p.fluidized_depth))
        .bind(5, finite(p.fluidized_depth_err))
        .bind(6, p.blocks)
        .bind(7, p.delta_blocks)
        .bind(8, result.converged ? 1 : 0)
        .bind(9, result.steady_time >= 0 ? finite(result.steady_time) : std::nullopt)
        .bind(10, finite(result.measure_start))
        .bind(11, finite(result.measure_end))
        .bind(12, finite(turns));
    q.run();
  }
  if (output.profiles && drum) {
    const engine::DepthProfile& p = result.depth;
    SqliteStatement q = db.prepare(
        "INSERT INTO depth_profiles (run_id, bin, depth, velocity, count) "
        "VALUES (?1, ?2, ?3, ?4, ?5)");
    for (std::size_t i = 0; i < p.depth.size(); ++i) {
      q.bind(1, id)
          .bind(2, static_cast<std::int64_t>(i))
          .bind(3, p.depth[i])
          .bind(4, i < p.velocity.size() ? finite(p.velocity[i]) : std::nullopt)
          .bind(5, i < p.count.size() ? finite(p.count[i]) : std::nullopt);
      q.run();
    }
  }
  if (output.profiles && !drum) {
    const engine::FreeSurfaceProfile& p = result.surface;
    SqliteStatement q = db.prepare(
        "INSERT INTO free_surface_profiles (run_id, bin, x, height, nfs, L_star, speed, "
        "local_froude) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    const auto at = [](const std::vector<double>& xs, std::size_t i) {
      return i < xs.size() && std::isfinite(xs[i]) ? std::optional(xs[i]) : std::nullopt;
    };
    for (std::size_t i = 0; i < p.x.size(); ++i) {
      q.bind(1, id)
          .bind(2, static_cast<std::int64_t>(i))
          .bind(3, p.x[i])
          .bind(4, at(p.height, i))
          .bind(5, at(p.nfs, i))
          .bind(6, at(p.L_star, i))
          .bind(7, at(p.speed, i))
          .bind(8, at(p.local_froude, i));
      q.run();
    }
  }
  if (output.samples) {
    SqliteStatement q = db.prepare(R"sql(
      INSERT INTO slurry_samples (run_id, sample, t_s, wall_follow, airborne, coverage,
        bed_angle, surface_speed, front, froude, kinetic_energy)
      VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11))sql");
    for (std::size_t i = 0; i < result.series.size(); ++i) {
      const engine::SlurrySample& s = result.series[i];
      const auto if_drum = [&](double x) { return drum ? finite(x) : std::nullopt; };
      const auto if_dam = [&](double x) { return drum ? std::nullopt : finite(x); };
      q.bind(1, id)
          .bind(2, static_cast<std::int64_t>(i))
          .bind(3, s.t)
          .bind(4, if_drum(s.drum.wall_follow))
          .bind(5, if_drum(s.drum.airborne))
          .bind(6, if_drum(s.drum.coverage))
          .bind(7, if_drum(s.drum.bed_angle))
          .bind(8, if_drum(s.drum.surface_speed))
          .bind(9, if_dam(s.front))
          .bind(10, if_dam(s.froude))
          .bind(11, finite(s.kinetic_energy));
      q.run();
    }
  }
  if (keep_final_state) {
    insert_final_state(db, id, result.final_state);
  }
  delete_checkpoint(db, id);
}

}  // namespace store_detail

}  // namespace sweep::orchestrator
