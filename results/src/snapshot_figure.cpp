#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sweep/engine/crowd_force.hpp"
#include "sweep/engine/state_io.hpp"
#include "sweep/orchestrator/config/run_config.hpp"
#include "sweep/results/run_figures.hpp"

namespace sweep::results {
namespace {

const char* const kFinalStateSql = R"sql(SELECT f.state, f.sim_time_s, f.n_agents, r.d, r.R,
       r.beta, r.Cv, r.m, r.config_json
FROM final_states f JOIN runs r ON r.run_id = f.run_id
WHERE f.run_id = ?1)sql";

// Mean velocity on a grid of square cells over [lo, hi]; cells with fewer than two agents
// are left out (one agent is not a field). Rows: cell centre x, y, arrow dx, dy, mean
// speed / U.
std::vector<std::vector<double>> coarse_grained_velocity(const engine::ParticleState& state,
                                                         const engine::Vec2& lo,
                                                         const engine::Vec2& hi, double size,
                                                         double U) {
  const int nx = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / size)));
  const int ny = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / size)));
  std::vector<engine::Vec2> sum(static_cast<std::size_t>(nx * ny), engine::Vec2::Zero());
  std::vector<int> count(sum.size(), 0);
  for (std::size_t k = 0; k < state.n_agents; ++k) {
    const int cx = std::clamp(static_cast<int>((state.r[k].x() - lo.x()) / size), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>((state.r[k].y() - lo.y()) / size), 0, ny - 1);
    sum[static_cast<std::size_t>(cy * nx + cx)] += state.v[k];
    count[static_cast<std::size_t>(cy * nx + cx)] += 1;
  }
  double fastest = 0;
  for (std::size_t c = 0; c < sum.size(); ++c)
    if (count[c] >= 2) fastest = std::max(fastest, (sum[c] / count[c]).norm());
  std::vector<std::vector<double>> rows;
  if (fastest <= 0) return rows;
  const double scale = 0.9 * size / fastest;  // the fastest cell's arrow spans 0.9 cells
  for (int cy = 0; cy < ny; ++cy) {
    for (int cx = 0; cx < nx; ++cx) {
      const std::size_t c = static_cast<std::size_t>(cy * nx + cx);
      if (count[c] < 2) continue;
      const engine::Vec2 mean = sum[c] / count[c];
      const double x = lo.x() + (cx + 0.5) * size - 0.5 * scale * mean.x();
      const double y = lo.y() + (cy + 0.5) * size - 0.5 * scale * mean.y();
      rows.push_back({x, y, scale * mean.x(), scale * mean.y(), mean.norm() / U});
    }
  }
  return rows;
}

}  // namespace

std::optional<Figure> snapshot_figure(const ResultsDatabase& db, const ChosenRun& run,
                                      SnapshotColour colour) {
  const SqlRows rows = db.query(kFinalStateSql, {run.run_id});
  if (rows.empty()) return std::nullopt;
  const engine::ParticleState state = engine::decode_checkpoint(rows.blob(0, "state"));
  const double d = rows.number_or_nan(0, "d");
  const double R = rows.number_or_nan(0, "R");
  const bool by_speed = colour == SnapshotColour::speed;
  // A slurry has no characteristic speed: its colours and arrows are in m/s.
  const double U = by_speed ? 1.0 : std::sqrt(rows.number_or_nan(0, "beta") * R);
  // The frame: the arena, or the slurry's grains (walls beyond them are cut off).
  engine::Vec2 lo(-R - 1.5 * d, -R - 1.5 * d), hi(R + 1.5 * d, R + 1.5 * d);
  if (by_speed) {
    lo = hi = state.n_agents > 0 ? state.r[0] : engine::Vec2::Zero();
    // A drum (R known) shows its whole ring; an incline only the part near its grains.
    const std::size_t framed = std::isfinite(R) && R > 0 ? state.size() : state.n_agents;
    for (std::size_t k = 0; k < framed; ++k) {
      lo = lo.cwiseMin(state.r[k]);
      hi = hi.cwiseMax(state.r[k]);
    }
    lo -= engine::Vec2(3 * d, 3 * d);
    hi += engine::Vec2(3 * d, 3 * d);
  }

  std::vector<double> panic;
  if (colour == SnapshotColour::panic) {
    // The crowd velocity v_c is not stored: recompute it from the state with the run's own
    // force law (one force evaluation).
    const orchestrator::RunConfig config = orchestrator::parse_canonical_config(
        nlohmann::json::parse(rows.text(0, "config_json")), "run " + run.run_id);
    const engine::ModelParams& model = config.sim.model;
    const engine::ForceField forces = engine::compute_forces(model, state);
    const double mb = model.m * model.beta;
    for (std::size_t k = 0; k < state.n_agents; ++k) {
      const double denominator = mb + model.Cv * model.d * forces.crowd_velocity[k].norm();
      panic.push_back(denominator > 0 ? mb / denominator : 1.0);
    }
  }

  Figure figure;
  const std::string short_id = run.run_id.substr(0, 8);
  const bool by_panic = colour == SnapshotColour::panic;
  figure.name = std::string(by_panic ? "snapshot_panic_" : "snapshot_") + short_id;
  // Two snapshots of one crowd run (v_theta, panic): the colour in the title keeps their
  // headings apart.
  figure.title = std::string("final state") +
                 (by_speed   ? ""
                  : by_panic ? " (colour: panic factor)"
                             : " (colour: v_theta)") +
                 ", " + run.label +
                 ", t = " + display_number(rows.number_or_nan(0, "sim_time_s"), 4) + " s";
  figure.caption =
      std::string("The run's final state: agents as disks of diameter d coloured by ") +
      (by_panic ? "their panic factor P = m beta / (m beta + Cv d |v_c|) (thesis fig. 5.11)"
                : "their tangential velocity v_theta / sqrt(beta R) (red: counter-clockwise)") +
      ", the wall particles in dark grey, and arrows of the velocity averaged over a square "
      "grid (cells with two agents or more; the longest arrow spans 0.9 cells) (thesis fig. "
      "5.1 d-f, 5.2).";
  if (by_speed)
    figure.caption =
        "The run's final state: grains as disks of diameter d coloured by their speed |v| "
        "[m/s], the wall particles (drum ring, incline floor, dam) in dark grey, and arrows of "
        "the velocity averaged over a square grid (cells with two grains or more; the longest "
        "arrow spans 0.9 cells) (thesis fig. 4.1, 4.2b, 4.3).";
  figure.sql = kFinalStateSql;
  figure.sql_parameters = {run.run_id};

  DataSeries agents{"agents",
                    {"x_m", "y_m", "radius_m",
                     by_speed   ? "speed_m_s"
                     : by_panic ? "panic"
                                : "vtheta_over_U"},
                    {}};
  double largest = 0;
  for (std::size_t k = 0; k < state.n_agents; ++k) {
    const engine::Vec2& r = state.r[k];
    const engine::Vec2& v = state.v[k];
    const double rn = r.norm();
    const double vtheta = rn > 0 ? (r.x() * v.y() - r.y() * v.x()) / rn / U : 0.0;
    const double value = by_speed ? v.norm() : by_panic ? panic[k] : vtheta;
    largest = std::max(largest, std::abs(value));
    agents.rows.push_back({r.x(), r.y(), d / 2, value});
  }
  DataSeries walls{"wall", {"x_m", "y_m", "radius_m"}, {}};
  for (std::size_t k = state.n_agents; k < state.size(); ++k) {
    const engine::Vec2& r = state.r[k];
    if (r.x() >= lo.x() && r.x() <= hi.x() && r.y() >= lo.y() && r.y() <= hi.y())
      walls.rows.push_back({r.x(), r.y(), d / 2});
  }
  const double cell = by_speed ? std::max((hi - lo).maxCoeff() / 20, 2 * d)
                               : 2 * R / std::clamp(static_cast<int>(std::lround(R / d)), 6, 20);
  const engine::Vec2 grid_lo = by_speed ? lo : engine::Vec2(-R, -R);
  const engine::Vec2 grid_hi = by_speed ? hi : engine::Vec2(R, R);
  DataSeries arrows{"coarse-grained velocity",
                    {"x_m", "y_m", "dx_m", "dy_m", by_speed ? "speed_m_s" : "speed_over_U"},
                    coarse_grained_velocity(state, grid_lo, grid_hi, cell, U)};
  figure.add_series(std::move(agents));
  figure.add_series(std::move(walls));
  figure.add_series(std::move(arrows));

  std::ostringstream gp;
  gp << "set size ratio -1\n"
     << "unset grid\n"
     << "set xrange [" << gnuplot_number(lo.x()) << ":" << gnuplot_number(hi.x()) << "]\n"
     << "set yrange [" << gnuplot_number(lo.y()) << ":" << gnuplot_number(hi.y()) << "]\n"
     << "set xlabel 'x [m]'\n"
     << "set ylabel 'y [m]'\n"
     << "set key below horizontal\n"
     << "set bmargin 6\n";
  if (by_speed) {
    gp << "set palette defined (0 '#440154', 0.5 '#21918c', 1 '#fde725')\n"
       << "set cbrange [0:" << gnuplot_number(largest > 0 ? largest : 1.0) << "]\n"
       << "set cblabel '|v| [m/s]'\n";
  } else if (by_panic) {
    gp << "set palette defined (0 '#440154', 0.5 '#21918c', 1 '#fde725')\n"
       << "set cbrange [*:1]\n"
       << "set cblabel 'panic factor P'\n";
  } else {
    const double range = largest > 0 ? largest : 1.0;
    gp << "set palette defined (-1 '#2166ac', 0 '#f7f7f7', 1 '#b2182b')\n"
       << "set cbrange [" << gnuplot_number(-range) << ":" << gnuplot_number(range) << "]\n"
       << "set cblabel 'v_θ / (βR)^{1/2}'\n";
  }
  gp << "plot data index 0 using 1:2:3:4 with circles lc palette fs solid 1.0 border lc rgb "
        "'gray40' title "
     << gnuplot_quote(by_speed   ? "grains (colour: speed)"
                      : by_panic ? "agents (colour: panic factor)"
                                 : "agents (colour: v_θ)")
     << ", \\\n     data index 1 using 1:2:3 with circles lc rgb 'gray20' fs solid 1.0 title "
        "'wall', \\\n     data index 2 using 1:2:3:4 with vectors head filled size screen "
        "0.008,20 lc rgb 'black' lw 1.5 title 'coarse-grained velocity'\n";
  figure.gnuplot = gp.str();
  return figure;
}

}  // namespace sweep::results
